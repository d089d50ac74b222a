// Wheelset-on-track options of `railval contact delta-r` and `conicity`.

#include "railval/contact_wheelset_options.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "railval/acquisition/input_error.hpp"
#include "railval/simulation/contact/profile_io.hpp"

namespace railval::app {
namespace {

constexpr double kMm = 1e-3;  // m per mm
namespace sc = simulation::contact;

// A profile named by a --wheel-* (role wheel) or --rail-* option: a
// two-column file whose name says neither kind takes the option's, and with
// --profile-kind-from-option every two-column file does.
sc::Profile read_as(const std::string& path, sc::ProfileKind role, bool kind_from_option) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (kind_from_option && ext != ".prw" && ext != ".prr")
    return sc::read_two_column_profile(path, role);
  return sc::read_profile(path, role);
}

void require_positive(double value, const char* option) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw_input_error({"command line", 0, option},
                      fmt::format("expected a positive finite value, got {}", value));
  }
}

}  // namespace

std::vector<CLI::Option*> add_wheelset_options(CLI::App& sub, WheelsetOptions& o,
                                               bool profiles_required) {
  std::vector<CLI::Option*> added{
      sub.add_option("--wheel-left", o.wheel_left,
                     "left wheel profile (.prw, or R*.dat two columns y z mm)"),
      sub.add_option("--wheel-right", o.wheel_right, "right wheel profile"),
      sub.add_option("--rail-left", o.rail_left, "left rail profile (.prr, or S*.dat)"),
      sub.add_option("--rail-right", o.rail_right, "right rail profile")};
  for (CLI::Option* profile : added) profile->required(profiles_required);
  added.push_back(
      sub.add_option("--gauge-mm", o.gauge_mm, "track gauge between the two rails' gauge points")
          ->capture_default_str());
  added.push_back(
      sub.add_option("--gauge-depth-mm", o.gauge_depth_mm,
                     "depth of each gauge point below its rail's highest point (EN: 14, GB: 16)")
          ->capture_default_str());
  added.push_back(sub.add_option("--diameter-left-mm", o.diameter_left_mm,
                                 "left wheel diameter at its profile's y = 0")
                      ->capture_default_str());
  added.push_back(sub.add_option("--diameter-right-mm", o.diameter_right_mm, "right wheel diameter")
                      ->capture_default_str());
  added.push_back(
      sub.add_option("--rail-inclination", o.rail_inclination,
                     "rail inclination 1:N applied to both rail files; 0 for files drawn inclined "
                     "(the shipped MBench_UIC60_v3.prr and SUIC519A.dat are: pass 0, or they are "
                     "inclined twice)")
          ->capture_default_str());
  added.push_back(
      sub.add_option("--flange-back-mm", o.flange_back_mm,
                     "distance between the inner faces of the wheels; each wheel profile's y = 0 "
                     "lies 70 mm outside its inner face (S1002, UIC 519)")
          ->capture_default_str());
  added.push_back(sub.add_flag(
      "--profile-kind-from-option", o.kind_from_option,
      "read every two-column profile file as the option naming it says (--wheel-*: wheel, "
      "--rail-*: rail) whatever its name (default: a name starting with R is a wheel, S a rail; "
      "any other name takes the option's kind)"));
  added.push_back(sub.add_flag(
      "--no-roll", o.no_roll,
      "shift the wheelset without rolling it, each wheel lowered onto its rail: the convention "
      "of the EN 15302 Annex E reference functions (default: the rigid wheelset rolls so both "
      "wheels touch, which moves the contacts by about (r0 + rail head radius) x roll)"));
  return added;
}

WheelsetProfiles::WheelsetProfiles(const WheelsetOptions& o)
    : wheel_left(read_as(o.wheel_left, sc::ProfileKind::kWheel, o.kind_from_option)),
      wheel_right(read_as(o.wheel_right, sc::ProfileKind::kWheel, o.kind_from_option)),
      rail_left(read_as(o.rail_left, sc::ProfileKind::kRail, o.kind_from_option)),
      rail_right(read_as(o.rail_right, sc::ProfileKind::kRail, o.kind_from_option)) {
  require_positive(o.gauge_mm, "--gauge-mm");
  require_positive(o.gauge_depth_mm, "--gauge-depth-mm");
  require_positive(o.diameter_left_mm, "--diameter-left-mm");
  require_positive(o.diameter_right_mm, "--diameter-right-mm");
  require_positive(o.flange_back_mm, "--flange-back-mm");
  if (!(o.rail_inclination == 0.0 || o.rail_inclination >= 5.0) ||
      !std::isfinite(o.rail_inclination)) {
    throw_input_error(
        {"command line", 0, "--rail-inclination"},
        fmt::format("expected N of 1:N (>= 5, e.g. 40 or 20) or 0 for a rail file drawn "
                    "inclined, got {}",
                    o.rail_inclination));
  }
  if (!(o.flange_back_mm < o.gauge_mm)) {
    throw_input_error(
        {"command line", 0, "--flange-back-mm"},
        fmt::format("expected a flange-back distance below the gauge ({} mm), got {} mm",
                    o.gauge_mm, o.flange_back_mm));
  }
  for (const auto& [profile, option, wheel] : {std::tuple{&wheel_left, "--wheel-left", true},
                                               {&wheel_right, "--wheel-right", true},
                                               {&rail_left, "--rail-left", false},
                                               {&rail_right, "--rail-right", false}}) {
    const bool is_wheel = profile->kind() == simulation::contact::ProfileKind::kWheel;
    if (is_wheel != wheel) {
      throw_input_error(
          {profile->source(), 0, option},
          fmt::format("expected a {} profile, got a {} profile (by its {}; a two-column file "
                      "named otherwise is read as its option says with --profile-kind-from-option)",
                      wheel ? "wheel" : "rail", is_wheel ? "wheel" : "rail",
                      std::filesystem::path(profile->source()).extension() == ".prw" ||
                              std::filesystem::path(profile->source()).extension() == ".prr"
                          ? "SIMPACK header"
                          : "file name"));
    }
  }
  setup.wheel_left = &wheel_left;
  setup.wheel_right = &wheel_right;
  setup.rail_left = &rail_left;
  setup.rail_right = &rail_right;
  setup.gauge = o.gauge_mm * kMm;
  setup.gauge_depth = o.gauge_depth_mm * kMm;
  setup.flange_back = o.flange_back_mm * kMm;
  setup.radius_left = 0.5 * o.diameter_left_mm * kMm;
  setup.radius_right = 0.5 * o.diameter_right_mm * kMm;
  setup.rail_inclination = o.rail_inclination == 0.0 ? 0.0 : std::atan(1.0 / o.rail_inclination);
  setup.keep_level = o.no_roll;
}

std::vector<double> wheelset_delta_r_mm(const WheelsetOptions& options,
                                        const std::vector<double>& y_mm) {
  const WheelsetProfiles profiles(options);
  const simulation::contact::WheelsetGeometry geometry(profiles.setup);
  std::vector<double> out;
  out.reserve(y_mm.size());
  for (const double y : y_mm) out.push_back(geometry.solve(y * kMm).delta_r() / kMm);
  return out;
}

}  // namespace railval::app
