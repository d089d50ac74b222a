#include "railval/calibration/load_steps.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"

namespace railval::calibration {
namespace {

// "W1" or "1" -> 1; nullopt for anything else (0, sign, spaces, overflow).
std::optional<int> parse_wheelset(std::string_view text) {
  if (!text.empty() && (text.front() == 'W' || text.front() == 'w')) text.remove_prefix(1);
  if (text.empty() || text.front() < '0' || text.front() > '9') return std::nullopt;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value < 1) return std::nullopt;
  return value;
}

std::vector<LoadStep> steps_from_table(const acquisition::CsvTable& table) {
  const std::size_t c_wheelset = table.require_column("wheelset");
  const std::size_t c_wheel = table.require_column("wheel");
  const std::size_t c_P = table.require_column("P_kN");
  const std::size_t c_Q = table.require_column("Q_kN");
  const std::size_t c_eP = table.require_column("eps_P");
  const std::size_t c_eQ = table.require_column("eps_Q");
  const auto c_angle = table.find_column("angle_deg");
  const auto c_group = table.find_column("bridge_group");
  const std::string& file = table.name();

  std::vector<LoadStep> steps;
  steps.reserve(table.rows());
  // (wheelset, side, group) -> line of its first step and whether it had an angle.
  std::map<std::tuple<int, char, std::string>, std::pair<std::int64_t, bool>> angle_use;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    LoadStep s;
    s.line = table.line_of(r);
    const std::string& ws = table.text(r, c_wheelset);
    const auto wheelset = parse_wheelset(ws);
    if (!wheelset) {
      throw_input_error({file, s.line, "wheelset"},
                        "expected a wheelset like W1 or 1, got '" + ws + "'");
    }
    s.wheelset = *wheelset;
    const std::string& wheel = table.text(r, c_wheel);
    if (wheel != "L" && wheel != "R") {
      throw_input_error({file, s.line, "wheel"}, "expected L or R, got '" + wheel + "'");
    }
    s.side = wheel[0];
    s.P_kN = table.number(r, c_P);
    s.Q_kN = table.number(r, c_Q);
    // A calibration rig loads a wheel with tens to hundreds of kN; beyond
    // kMaxLoadStep_kN the figure is a typo or a unit (N for kN), and its
    // fit would be nonsense (P = 1e308 kN gave an infinite error and Kp ~ 0).
    for (const auto& [value, column] : {std::pair{s.P_kN, "P_kN"}, std::pair{s.Q_kN, "Q_kN"}}) {
      if (!(std::abs(value) <= kMaxLoadStep_kN)) {
        throw_input_error({file, s.line, column},
                          fmt::format("expected a load within +-{:g} kN (a wheel on a "
                                      "calibration rig), got {} kN",
                                      kMaxLoadStep_kN, value));
      }
    }
    s.eps_P = table.number(r, c_eP);
    s.eps_Q = table.number(r, c_eQ);
    if (c_angle) s.angle_deg = table.optional_number(r, *c_angle);
    if (c_group) {
      s.group = table.text(r, *c_group);
      if (!s.group.empty() && !is_valid_group_name(s.group)) {
        throw_input_error(
            {file, s.line, "bridge_group"},
            "expected a group name of letters, digits, '_' or '-', got '" + s.group + "'");
      }
    }
    const auto key = std::make_tuple(s.wheelset, s.side, s.group);
    const auto [it, inserted] = angle_use.try_emplace(key, s.line, s.angle_deg.has_value());
    if (!inserted && it->second.second != s.angle_deg.has_value()) {
      throw_input_error({file, s.line, "angle_deg"},
                        "expected " + std::string(it->second.second ? "an angle" : "no angle") +
                            " as on line " + std::to_string(it->second.first) +
                            " for the same wheel and bridge group, got " +
                            (s.angle_deg ? "an angle" : "an empty field"));
    }
    steps.push_back(std::move(s));
  }
  if (steps.empty()) throw_input_error({file, 0, {}}, "expected load steps, got none");
  return steps;
}

}  // namespace

bool is_valid_group_name(std::string_view group) {
  if (group.empty()) return false;
  for (const char c : group) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::vector<LoadStep> read_load_steps(const std::filesystem::path& csv) {
  return steps_from_table(acquisition::CsvTable::read(csv));
}

std::vector<LoadStep> parse_load_steps(std::string_view text, const std::string& name) {
  return steps_from_table(acquisition::CsvTable::parse(text, name));
}

}  // namespace railval::calibration
