#pragma once
// The wheelset-on-track options shared by `railval contact delta-r` and
// `railval contact conicity`, and the rolling radius difference they define.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "railval/simulation/contact/profile.hpp"
#include "railval/simulation/contact/wheelset_geometry.hpp"

namespace railval::app {

struct WheelsetOptions {
  std::string wheel_left;
  std::string wheel_right;
  std::string rail_left;
  std::string rail_right;
  double gauge_mm = 1435.0;         // between the gauge points
  double gauge_depth_mm = 14.0;     // gauge points this far below the rail's highest point
  double diameter_left_mm = 920.0;  // at the wheel profile's y = 0
  double diameter_right_mm = 920.0;
  double rail_inclination = 40.0;  // 1:N, 0 = the rail file is already inclined
  double flange_back_mm = 1360.0;  // between the inner faces of the wheels
  bool no_roll = false;            // keep the wheelset level (the EN 15302 Annex E convention)
  bool kind_from_option = false;   // two-column files: the option's kind, whatever the name
};

// Registers --wheel-left ... --flange-back-mm on `sub`; the four profile
// options are required unless `profiles_required` is false (a command with
// another source, as conicity's --delta-r, checks them itself). Returns the
// options it registered.
std::vector<CLI::Option*> add_wheelset_options(CLI::App& sub, WheelsetOptions& options,
                                               bool profiles_required = true);

// The four profiles read and checked, and the wheelset setup over them (the
// setup points into this object: keep it alive while the setup is used).
// Throws InputError for unreadable profiles, a wheel given as rail (or the
// reverse) and out-of-range sizes.
struct WheelsetProfiles {
  explicit WheelsetProfiles(const WheelsetOptions& options);
  WheelsetProfiles(const WheelsetProfiles&) = delete;
  WheelsetProfiles& operator=(const WheelsetProfiles&) = delete;

  simulation::contact::Profile wheel_left, wheel_right, rail_left, rail_right;
  simulation::contact::WheelsetSetup setup;
};

// Rolling radius difference rL - rR in mm at wheelset lateral shifts y_mm
// (to the left), no yaw. Throws InputError for unreadable profiles and
// std::runtime_error where no contact is found.
std::vector<double> wheelset_delta_r_mm(const WheelsetOptions& options,
                                        const std::vector<double>& y_mm);

}  // namespace railval::app
