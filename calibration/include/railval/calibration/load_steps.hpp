#pragma once
// Static-calibration load steps: one row per applied load on one wheel
// (docs/formats.md). CSV columns, in any order:
//   wheelset   "W1" or "1" (wheelset number n >= 1, vehicle-fixed, docs/formats.md, "Conventions")
//   wheel      "L" or "R" (seen from vehicle end 1)
//   P_kN       applied vertical force [kN], positive upward on the wheel
//   Q_kN       applied lateral force [kN], positive toward the track centre
//   eps_P      vertical-bridge reading [file strain unit, ue or mV/V]
//   eps_Q      lateral-bridge reading [file strain unit]
//   angle_deg  optional: wheel rotation angle of the step [deg]
//   bridge_group optional: bridge group name (letters, digits, '_', '-')
// Each (wheel, group, angle) gets its own matrix in the fit.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railval::calibration {

struct LoadStep {
  int wheelset = 0;                 // n of W<n>, >= 1
  char side = 'L';                  // 'L' or 'R'
  std::string group;                // bridge group, empty = the wheel's only group
  std::optional<double> angle_deg;  // wheel rotation angle [deg], unset = angle-independent
  double P_kN = 0.0;                // applied vertical force [kN]
  double Q_kN = 0.0;                // applied lateral force [kN]
  double eps_P = 0.0;               // vertical bridge [strain unit]
  double eps_Q = 0.0;               // lateral bridge [strain unit]
  std::int64_t line = 0;            // 1-based line in the CSV (for messages)
};

// Largest |P_kN|, |Q_kN| of a load step: 10 MN, far above any wheel load.
inline constexpr double kMaxLoadStep_kN = 1e4;

// Reads and checks the load-step CSV. Throws InputError naming file, line and
// column for a missing column, a bad wheelset/wheel/group field, an empty,
// non-numeric or non-finite number, a load beyond kMaxLoadStep_kN, or a
// (wheel, group) whose rows mix steps with and without angle_deg.
std::vector<LoadStep> read_load_steps(const std::filesystem::path& csv);
// Same from memory; `name` is the file name used in messages.
std::vector<LoadStep> parse_load_steps(std::string_view text, const std::string& name);

// True for a bridge group name usable as a channel suffix: [A-Za-z0-9_-]+.
bool is_valid_group_name(std::string_view group);

}  // namespace railval::calibration
