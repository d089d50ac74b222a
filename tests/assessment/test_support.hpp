#pragma once
// Helpers shared by the assessment tests: constructed in-memory records and
// a scratch directory.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"

namespace railval::assessment::testing {

inline std::filesystem::path scratch_dir(const std::string& name) {
  const char* env = std::getenv("RAILVAL_TEST_TMP");
  std::filesystem::path dir =
      (env ? std::filesystem::path(env) : std::filesystem::temp_directory_path()) /
      ("assessment_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Record with time_s at fs [Hz] for duration [s]; optional distance_m = d0 + v t
// and speed_kmh = 3.6 v.
inline acquisition::Record make_record(double fs_hz, double duration_s, bool with_distance,
                                       double speed_m_s = 19.7, double d0_m = 100.013) {
  acquisition::Record r;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * fs_hz)) + 1;
  std::vector<double> t(n), d(n), v(n, 3.6 * speed_m_s);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) / fs_hz;
    d[i] = d0_m + speed_m_s * t[i];
  }
  r.add_channel({"time_s", "s"}, t);
  if (with_distance) {
    r.add_channel({"distance_m", "m"}, d);
    r.add_channel({"speed_kmh", "km/h"}, v);
  }
  return r;
}

inline void add_signal(acquisition::Record& r, const std::string& name, const std::string& unit,
                       const std::function<double(double)>& f_of_t) {
  const auto& t = r.column("time_s");
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = f_of_t(t[i]);
  r.add_channel({name, unit}, x);
}

// Smooth bump exp(-(t - t0)^2 / (2 sigma^2)), peak 1 at t0.
inline double bump(double t, double t0, double sigma) {
  const double u = (t - t0) / sigma;
  return std::exp(-0.5 * u * u);
}

}  // namespace railval::assessment::testing
