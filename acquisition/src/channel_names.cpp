#include "railval/acquisition/channel_names.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace railval::acquisition {
namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

bool is_strain_unit(std::string_view unit) {
  return unit == kMicrostrain || unit == kMillivoltPerVolt;
}

std::optional<WheelChannel> parse_wheel_channel(std::string_view name) {
  // W<n>.<L|R>.<quantity>[.<group>]
  if (name.size() < 6 || name[0] != 'W') return std::nullopt;
  const auto dot1 = name.find('.');
  if (dot1 == std::string_view::npos || dot1 < 2) return std::nullopt;
  int wheelset = 0;
  const auto* first = name.data() + 1;
  const auto* last = name.data() + dot1;
  const auto [ptr, ec] = std::from_chars(first, last, wheelset);
  if (ec != std::errc() || ptr != last || wheelset < 1) return std::nullopt;
  if (name.size() < dot1 + 4) return std::nullopt;
  const char side = name[dot1 + 1];
  if ((side != 'L' && side != 'R') || name[dot1 + 2] != '.') return std::nullopt;
  std::string_view rest = name.substr(dot1 + 3);
  if (rest.empty()) return std::nullopt;
  WheelChannel channel;
  channel.wheelset = wheelset;
  channel.side = side;
  const auto dot2 = rest.find('.');
  if (dot2 != std::string_view::npos) {
    channel.group = std::string(rest.substr(dot2 + 1));
    rest = rest.substr(0, dot2);
    if (rest.empty() || channel.group.empty()) return std::nullopt;
  }
  channel.quantity = std::string(rest);
  return channel;
}

std::string wheel_id(int wheelset, char side) {
  return "W" + std::to_string(wheelset) + "." + side;
}

std::string wheel_channel_name(int wheelset, char side, std::string_view quantity,
                               std::string_view group) {
  std::string name = wheel_id(wheelset, side) + "." + std::string(quantity);
  if (!group.empty()) name += "." + std::string(group);
  return name;
}

bool is_strain_channel(std::string_view name) {
  const auto channel = parse_wheel_channel(name);
  return channel && (channel->quantity == "eps_P" || channel->quantity == "eps_Q");
}

bool is_acceleration_channel(std::string_view name) {
  return name.size() > 6 && (ends_with(name, ".acc_y") || ends_with(name, ".acc_z"));
}

std::string unit_for_channel(std::string_view name, std::string_view strain_unit) {
  if (name == kTimeChannel) return "s";
  if (is_strain_channel(name)) return std::string(strain_unit);
  if (is_acceleration_channel(name)) return "m/s^2";
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 10> kSuffixUnits{{
      {"_s", "s"},
      {"_m", "m"},
      {"_mm", "mm"},
      {"_kmh", "km/h"},
      {"_ms", "m/s"},
      {"_kN", "kN"},
      {"_N", "N"},
      {"_deg", "deg"},
      {"_rad", "rad"},
      {"_Hz", "Hz"},
  }};
  for (const auto& [suffix, unit] : kSuffixUnits) {
    if (ends_with(name, suffix)) return std::string(unit);
  }
  return {};
}

}  // namespace railval::acquisition
