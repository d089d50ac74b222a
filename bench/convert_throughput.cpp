// convert_throughput: strain -> force conversion speed and memory against
// baselines measured in the same run (issue 2, item 9; docs/performance.md).
//
//   convert_throughput --scratch /tmp/railval_bench [--min-mb 200] [--repeats 3]
//                      [--railval build/apps/railval] [--pandas bench/pandas_convert.py]
//
// 1. Generates a seeded synthetic record of >= min-mb MB in CSV, its HDF5
//    twin (same numbers) and the calibration steps; fits the calibration.
// 2. Times, repeats times, each candidate right after its baseline (so slow
//    drift of a shared machine hits both alike), and reports the best time:
//      CSV parse (open_record, read every block, discard)  vs CSV->HDF5 and CSV->CSV convert
//      HDF5 read + write of the same datasets (no arithmetic) vs HDF5->HDF5 convert
//    Ratios are input throughput of the candidate over the baseline's.
// 3. Peak RSS (ru_maxrss from wait4) of a CSV->HDF5 conversion run as a child
//    process (`railval convert` when --railval is given, else this program
//    in its --child-convert mode) for the record (1x) and one 4x as long
//    (generated for this step, then removed); also the bare parse and
//    CSV->CSV the same way, to show where memory goes.
// 4. With --pandas: the pandas/numpy way (read_csv, lstsq fit, solve, to_csv)
//    on the same files as a child process, against railval's fit + CSV->CSV
//    convert in this process.
// Timings go to stdout; nothing here is a pass/fail test.

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/calibration.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/convert.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"
#include "railval/datasets/synthetic_test.hpp"

namespace {

namespace fs = std::filesystem;
namespace acq = railval::acquisition;
namespace cal = railval::calibration;
namespace ds = railval::datasets;

using Clock = std::chrono::steady_clock;

double seconds_of(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double mb(const fs::path& p) { return static_cast<double>(fs::file_size(p)) / 1e6; }

// Baseline: read every block of a record and discard it.
std::uint64_t bare_read(const fs::path& in) {
  auto reader = acq::open_record(in);
  acq::Block block;
  std::uint64_t rows = 0;
  double sink = 0;
  while (const std::size_t n = reader->read(block)) {
    rows += n;
    sink += block.at(n - 1, 0);  // touch the data so nothing is skipped
  }
  if (sink < 0) std::cout << "";  // keep `sink` alive
  return rows;
}

// Baseline: read every block and write it unchanged (same datasets, no arithmetic).
void bare_copy(const fs::path& in, const fs::path& out) {
  auto reader = acq::open_record(in);
  auto writer = acq::create_record(out, reader->header());
  acq::Block block;
  while (reader->read(block)) writer->write(block);
  writer->commit();
}

cal::ConvertOptions quiet() {
  cal::ConvertOptions o;
  o.progress = false;
  return o;
}

struct Timing {
  std::string name;
  std::vector<double> s;
  double best() const { return *std::min_element(s.begin(), s.end()); }
  double median() const {
    std::vector<double> v = s;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
};

struct ChildResult {
  double wall_s = 0;
  long max_rss_kb = 0;
  int status = -1;
};

ChildResult run_child(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ChildResult r;
  std::fflush(stdout);  // so the child's output cannot reorder ours
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    // The child's own report ("converted ... rows") would interleave with the
    // table: its stdout goes to /dev/null, stderr stays for errors.
    const int null_fd = open("/dev/null", O_WRONLY);
    if (null_fd >= 0) dup2(null_fd, STDOUT_FILENO);
    execv(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed");
  rusage usage{};
  int status = 0;
  if (wait4(pid, &status, 0, &usage) != pid) throw std::runtime_error("wait4 failed");
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.max_rss_kb = usage.ru_maxrss;  // kilobytes on Linux
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

int child_convert(const fs::path& in, const fs::path& cal_toml, const fs::path& out) {
  const cal::Calibration c = cal::read_calibration_toml(cal_toml);
  cal::convert_record(in, c, quiet(), out);
  return 0;
}

void usage() {
  std::cerr << "usage: convert_throughput --scratch DIR [--min-mb 200] [--repeats 3]\n"
               "                          [--railval PATH] [--pandas SCRIPT] [--keep]\n"
               "       convert_throughput --child-convert IN CAL.toml OUT\n"
               "       convert_throughput --child-read IN\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> a(argv + 1, argv + argc);
    if (a.size() == 4 && a[0] == "--child-convert") return child_convert(a[1], a[2], a[3]);
    if (a.size() == 2 && a[0] == "--child-read") return bare_read(a[1]) > 0 ? 0 : 1;
    fs::path scratch, railval_exe, pandas_script;
    double min_mb = 200;
    int repeats = 3;
    bool keep = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      auto value = [&]() -> std::string {
        if (i + 1 >= a.size()) throw std::runtime_error(a[i] + ": expected a value");
        return a[++i];
      };
      if (a[i] == "--scratch") scratch = value();
      else if (a[i] == "--min-mb") min_mb = std::stod(value());
      else if (a[i] == "--repeats") repeats = std::stoi(value());
      else if (a[i] == "--railval") railval_exe = value();
      else if (a[i] == "--pandas") pandas_script = value();
      else if (a[i] == "--keep") keep = true;
      else {
        usage();
        return 2;
      }
    }
    if (scratch.empty() || repeats < 1) {
      usage();
      return 2;
    }
    fs::create_directories(scratch);

    // --- 1. Data -----------------------------------------------------------
    ds::SyntheticOptions o;  // 2 kHz, 4 wheelsets, 2 carbody locations
    o.block_rows = 16384;
    {
      // Bytes per CSV row from a 5 s probe, to size the record to min_mb.
      ds::SyntheticOptions probe = o;
      probe.duration_s = 5;
      ds::write_field_record(scratch / "probe.csv", ds::make_truth(probe), probe, {});
      const double per_s = mb(scratch / "probe.csv") / probe.duration_s;
      fs::remove(scratch / "probe.csv");
      o.duration_s = std::ceil(1.02 * min_mb / per_s);
    }
    // The RSS pair: the main record (1x) and one 4x as long. The 1x record
    // must be longer than the CSV line reader's fixed window (fccp
    // LineReader: 3 x 16 MiB, touched page by page as the input arrives),
    // else the comparison would show that window filling, not growth.
    ds::SyntheticOptions longer = o;
    longer.duration_s = 4 * o.duration_s;
    const fs::path csv = scratch / "record.csv", h5 = scratch / "record.h5";
    const fs::path csv_4x = scratch / "record_4x.csv";
    const fs::path steps = scratch / "calibration_steps.csv", cal_toml = scratch / "calibration.toml";
    const double t_gen = seconds_of([&] {
      const auto truth = ds::make_truth(o);
      ds::write_calibration_steps(steps, truth, o);
      ds::write_field_record(csv, truth, o, {});
      ds::write_field_record(h5, truth, o, {});
    });
    cal::Calibration calibration;
    const auto fit = cal::fit_calibration(cal::read_load_steps(steps), cal::FitOptions{},
                                          calibration, steps.string());
    if (!fit.ok) throw std::runtime_error("fit refused: " + fit.message);
    cal::write_calibration_toml(calibration, cal_toml);
    const std::uint64_t rows = bare_read(csv);  // also warms the page cache
    bare_read(h5);
    const std::size_t channels = acq::open_record(csv)->header().channels.size();
    std::printf("record: %.0f s at %.0f Hz, %llu rows x %zu channels; CSV %.1f MB, HDF5 %.1f MB "
                "(generated in %.1f s)\n",
                o.duration_s, o.rate_hz, static_cast<unsigned long long>(rows), channels, mb(csv),
                mb(h5), t_gen);

    // --- 2. Throughput -------------------------------------------------------
    const fs::path out_h5 = scratch / "out.h5", out_csv = scratch / "out.csv";
    const fs::path out_copy = scratch / "copy.h5", out_h5h5 = scratch / "out_from_h5.h5";
    Timing parse{"CSV bare parse", {}}, c2h{"CSV->HDF5 convert", {}},
        c2c{"CSV->CSV convert", {}}, copy{"HDF5 bare read+write", {}},
        h2h{"HDF5->HDF5 convert", {}};
    // Each timed run starts with the previous outputs removed and the dirty
    // pages written back (sync), so no run pays for another's writeback; the
    // order within each pair alternates between repeats.
    auto timed = [&](Timing& t, const std::function<void()>& f) {
      for (const auto& p : {out_h5, out_csv, out_copy, out_h5h5}) fs::remove(p);
      ::sync();
      t.s.push_back(seconds_of(f));
    };
    for (int r = 0; r < repeats; ++r) {
      const auto do_parse = [&] { timed(parse, [&] { bare_read(csv); }); };
      const auto do_c2h = [&] {
        timed(c2h, [&] { cal::convert_record(csv, calibration, quiet(), out_h5); });
      };
      const auto do_c2c = [&] {
        timed(c2c, [&] { cal::convert_record(csv, calibration, quiet(), out_csv); });
      };
      const auto do_copy = [&] { timed(copy, [&] { bare_copy(h5, out_copy); }); };
      const auto do_h2h = [&] {
        timed(h2h, [&] { cal::convert_record(h5, calibration, quiet(), out_h5h5); });
      };
      if (r % 2 == 0) {
        do_parse(), do_c2h(), do_c2c(), do_copy(), do_h2h();
      } else {
        do_c2c(), do_c2h(), do_parse(), do_h2h(), do_copy();
      }
    }
    for (const auto& p : {out_h5, out_csv, out_copy, out_h5h5}) fs::remove(p);
    const double in_csv = mb(csv), in_h5 = mb(h5);
    std::printf("\n%-22s %9s %9s %10s   (best of %d; input MB / best s)\n", "", "best s",
                "median s", "MB/s", repeats);
    for (const Timing* t : {&parse, &c2h, &c2c, &copy, &h2h}) {
      const double size = t == &copy || t == &h2h ? in_h5 : in_csv;
      std::printf("%-22s %9.3f %9.3f %10.1f\n", t->name.c_str(), t->best(), t->median(),
                  size / t->best());
    }
    std::printf("\nratio CSV->HDF5 convert / CSV bare parse   = %.2fx  (target >= 0.80x)\n",
                parse.best() / c2h.best());
    std::printf("ratio CSV->CSV  convert / CSV bare parse   = %.2fx  (reported)\n",
                parse.best() / c2c.best());
    std::printf("ratio HDF5->HDF5 convert / HDF5 read+write = %.2fx  (target >= 0.50x)\n",
                copy.best() / h2h.best());

    // --- 3. Peak RSS -----------------------------------------------------------
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    auto convert_child = [&](const fs::path& in, const fs::path& out) {
      std::vector<std::string> argv;
      if (!railval_exe.empty()) {
        argv = {fs::absolute(railval_exe).string(), "convert", in.string(), "--calibration",
                cal_toml.string(), "-o", out.string()};
      } else {
        argv = {self, "--child-convert", in.string(), cal_toml.string(), out.string()};
      }
      const ChildResult r = run_child(argv);
      fs::remove(out);
      if (r.status != 0) throw std::runtime_error(argv[0] + " exited with " + std::to_string(r.status));
      return r;
    };
    ds::write_field_record(csv_4x, ds::make_truth(longer), longer, {});
    const ChildResult rss1 = convert_child(csv, scratch / "rss1.h5");
    const ChildResult rss4 = convert_child(csv_4x, scratch / "rss4.h5");
    std::printf("\npeak RSS, CSV->HDF5 convert as a child process (%s):\n",
                railval_exe.empty() ? "this program --child-convert" : "railval convert");
    std::printf("  1x record (%.0f s, %.0f MB): %ld kB in %.2f s\n", o.duration_s, in_csv,
                rss1.max_rss_kb, rss1.wall_s);
    std::printf("  4x record (%.0f s, %.0f MB): %ld kB in %.2f s\n", longer.duration_s, mb(csv_4x),
                rss4.max_rss_kb, rss4.wall_s);
    std::printf("ratio peak RSS 4x / 1x = %.3f  (target within 10 %%: 0.90 .. 1.10)\n",
                static_cast<double>(rss4.max_rss_kb) / static_cast<double>(rss1.max_rss_kb));
    // Where the memory goes: the same for the bare parse (reader alone) and
    // for CSV->CSV (no HDF5 writer).
    const ChildResult read1 = run_child({self, "--child-read", csv.string()});
    const ChildResult read4 = run_child({self, "--child-read", csv_4x.string()});
    std::printf("  bare CSV parse alone: 1x %ld kB, 4x %ld kB (ratio %.3f)\n", read1.max_rss_kb,
                read4.max_rss_kb,
                static_cast<double>(read4.max_rss_kb) / static_cast<double>(read1.max_rss_kb));
    const ChildResult csv1 = run_child({self, "--child-convert", csv.string(), cal_toml.string(),
                                        (scratch / "rss1.csv").string()});
    const ChildResult csv4 = run_child({self, "--child-convert", csv_4x.string(), cal_toml.string(),
                                        (scratch / "rss4.csv").string()});
    fs::remove(csv_4x);  // the largest file; not needed below
    fs::remove(scratch / "rss1.csv");
    fs::remove(scratch / "rss4.csv");
    std::printf("  CSV->CSV convert:     1x %ld kB, 4x %ld kB (ratio %.3f)\n", csv1.max_rss_kb,
                csv4.max_rss_kb,
                static_cast<double>(csv4.max_rss_kb) / static_cast<double>(csv1.max_rss_kb));

    // --- 4. pandas -------------------------------------------------------------
    if (!pandas_script.empty()) {
      const fs::path out_pd = scratch / "out_pandas.csv", out_rv = scratch / "out_railval.csv";
      const double t_rv = seconds_of([&] {
        cal::Calibration c;
        const auto f = cal::fit_calibration(cal::read_load_steps(steps), cal::FitOptions{}, c,
                                            steps.string());
        if (!f.ok) throw std::runtime_error(f.message);
        cal::convert_record(csv, c, quiet(), out_rv);
      });
      const ChildResult pd = run_child({"/usr/bin/python3", fs::absolute(pandas_script).string(),
                                        steps.string(), csv.string(), out_pd.string()});
      if (pd.status != 0) throw std::runtime_error("pandas script failed");
      std::printf("\nfit + CSV->CSV convert: railval %.2f s (in process), pandas/numpy %.2f s "
                  "(child, incl. interpreter start), peak RSS pandas %ld kB\n",
                  t_rv, pd.wall_s, pd.max_rss_kb);
      std::printf("ratio railval / pandas throughput = %.1fx\n", pd.wall_s / t_rv);
      fs::remove(out_pd);
      fs::remove(out_rv);
    }
    if (!keep) {
      for (const auto& p : {csv, h5, steps, cal_toml}) fs::remove(p);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "convert_throughput: " << e.what() << "\n";
    return 1;
  }
}
