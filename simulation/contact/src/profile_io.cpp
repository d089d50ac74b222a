#include "railval/simulation/contact/profile_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::simulation::contact {
namespace {

constexpr double kMPerMm = 1e-3;

std::vector<std::string> read_lines(const std::string& path) {
  std::istringstream in(acquisition::read_input_text(path, "profile file"));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split_blanks(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

double parse_number(std::string_view text, const InputLocation& at, std::string_view what) {
  double v = 0.0;
  if (!acquisition::parse_double(text, v)) {
    throw_input_error(at, fmt::format("expected a number for {}, got '{}'", what, text));
  }
  return v;
}

// Parses the numeric fields of one point line into y, z (file units).
ProfilePoint parse_point(const std::vector<std::string_view>& f, const InputLocation& at) {
  return {parse_number(f[0], at, "y"), parse_number(f[1], at, "z")};
}

// Removes a '!' comment that is not inside single quotes.
std::string_view strip_comment(std::string_view s) {
  bool quoted = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\'') quoted = !quoted;
    if (s[i] == '!' && !quoted) return trim(s.substr(0, i));
  }
  return trim(s);
}

struct HeaderValue {
  std::string text;
  std::int64_t line = 0;
};

}  // namespace

Profile read_two_column_profile(const std::string& path, ProfileKind kind) {
  const auto lines = read_lines(path);
  std::vector<ProfilePoint> points;
  std::vector<std::int64_t> where;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto row = static_cast<std::int64_t>(i + 1);
    const std::string_view s = trim(lines[i]);
    if (s.empty() || s.front() == '#' || s.front() == '%') continue;
    const auto f = split_blanks(s);
    if (f.size() != 2) {
      throw_input_error({path, row},
                        fmt::format("expected two columns 'y z' in mm, got {} fields", f.size()));
    }
    const ProfilePoint p = parse_point(f, {path, row});
    points.push_back({p.y * kMPerMm, p.z * kMPerMm});
    where.push_back(row);
  }
  return Profile(kind, std::move(points), path, std::move(where));
}

Profile read_simpack_profile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".prw" && ext != ".prr") {
    throw_input_error({path}, fmt::format("expected a .prw or .prr file, got '{}'", ext));
  }
  const auto lines = read_lines(path);
  enum class Section { kNone, kHeader, kSpline, kPoints, kDone };
  Section section = Section::kNone;
  std::map<std::string, HeaderValue> keys;  // "header.type", "spline.mirror.y", ...
  std::vector<ProfilePoint> raw;
  std::vector<std::int64_t> where;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto row = static_cast<std::int64_t>(i + 1);
    const std::string_view s = trim(lines[i]);
    if (s.empty() || s.front() == '!') continue;
    const auto next = [&](Section from, Section to) {
      if (section != from) {
        throw_input_error({path, row}, fmt::format("expected '{}' only after the preceding "
                                                   "section, got it out of order",
                                                   s));
      }
      section = to;
    };
    if (s == "header.begin") {
      next(Section::kNone, Section::kHeader);
      continue;
    }
    if (s == "header.end") {
      next(Section::kHeader, Section::kNone);
      continue;
    }
    if (s == "spline.begin") {
      next(Section::kNone, Section::kSpline);
      continue;
    }
    if (s == "point.begin") {
      next(Section::kSpline, Section::kPoints);
      continue;
    }
    if (s == "point.end") {
      next(Section::kPoints, Section::kSpline);
      continue;
    }
    if (s == "spline.end") {
      next(Section::kSpline, Section::kDone);
      continue;
    }
    if (section == Section::kPoints) {
      const auto f = split_blanks(s);
      if (f.size() != 2 && f.size() != 3) {
        throw_input_error(
            {path, row},
            fmt::format("expected 'y z [weight]' on a point line, got {} fields", f.size()));
      }
      raw.push_back(parse_point(f, {path, row}));
      where.push_back(row);
      continue;
    }
    if (section != Section::kHeader && section != Section::kSpline) {
      throw_input_error({path, row},
                        fmt::format("expected a comment or a section keyword, got '{}'", s));
    }
    const std::string_view body = strip_comment(s);
    const auto eq = body.find('=');
    if (eq == std::string_view::npos) {
      throw_input_error({path, row}, fmt::format("expected 'key = value', got '{}'", body));
    }
    const std::string key = std::string(section == Section::kHeader ? "header." : "spline.") +
                            std::string(trim(body.substr(0, eq)));
    if (const auto it = keys.find(key); it != keys.end()) {
      throw_input_error(
          {path, row, key},
          fmt::format("expected each key once, got it again (first on row {})", it->second.line));
    }
    keys[key] = {std::string(trim(body.substr(eq + 1))), row};
  }
  if (section != Section::kDone) {
    throw_input_error({path, static_cast<std::int64_t>(lines.size())},
                      "expected 'spline.end' closing the point data, got end of file");
  }

  // Every key the shipped SIMPACK v1 files use; anything else is refused so
  // that an option we do not apply is never ignored silently.
  static const char* const kKnown[] = {
      "header.version",     "header.type",        "spline.approx.smooth", "spline.file",
      "spline.file.mtime",  "spline.comment",     "spline.type",          "spline.point.dist.min",
      "spline.shift.y",     "spline.shift.z",     "spline.rotate",        "spline.bound.y.min",
      "spline.bound.y.max", "spline.bound.z.min", "spline.bound.z.max",   "spline.mirror.y",
      "spline.mirror.z",    "spline.inversion",   "spline.units.len.f",   "spline.units.ang.f"};
  for (const auto& [key, value] : keys) {
    bool known = false;
    for (const char* k : kKnown) known = known || key == k;
    if (!known) {
      throw_input_error({path, value.line, key},
                        "expected a SIMPACK v1 profile key, got an unknown key");
    }
  }
  const auto number =
      [&](const std::string& key) -> std::optional<std::pair<double, std::int64_t>> {
    const auto it = keys.find(key);
    if (it == keys.end()) return std::nullopt;
    return std::pair{parse_number(it->second.text, {path, it->second.line, key}, key),
                     it->second.line};
  };
  const auto required = [&](const std::string& key) {
    const auto v = number(key);
    if (!v) throw_input_error({path, 0, key}, "expected this key in the header, got none");
    return *v;
  };
  const auto flag = [&](const std::string& key) {
    const auto [v, line] = required(key);
    if (v != 0.0 && v != 1.0) {
      throw_input_error({path, line, key}, fmt::format("expected 0 or 1, got {}", v));
    }
    return v == 1.0;
  };

  if (const auto [v, line] = required("header.version"); v != 1.0) {
    throw_input_error({path, line, "header.version"}, fmt::format("expected 1, got {}", v));
  }
  const auto [type, type_line] = required("header.type");
  const double want_type = ext == ".prw" ? 1.0 : 0.0;
  if (type != want_type) {
    throw_input_error({path, type_line, "header.type"},
                      fmt::format("expected {} ({} profile, as the extension says), got {}",
                                  want_type, ext == ".prw" ? "wheel" : "rail", type));
  }
  for (const char* key : {"spline.shift.y", "spline.shift.z", "spline.rotate",
                          "spline.approx.smooth", "spline.point.dist.min"}) {
    if (const auto v = number(key); v && v->first != 0.0) {
      throw_input_error(
          {path, v->second, key},
          fmt::format("expected 0 (this reader does not apply it), got {}", v->first));
    }
  }
  for (const char* axis : {"y", "z"}) {
    const auto lo = number(fmt::format("spline.bound.{}.min", axis));
    const auto hi = number(fmt::format("spline.bound.{}.max", axis));
    // SIMPACK disables a bound by min > max, as the shipped files do.
    if (lo && hi && lo->first <= hi->first) {
      throw_input_error({path, lo->second, fmt::format("spline.bound.{}.min", axis)},
                        fmt::format("expected an inactive bound (min > max; this reader does not "
                                    "clip), got min {} <= max {}",
                                    lo->first, hi->first));
    }
  }
  const bool mirror_y = flag("spline.mirror.y");
  const bool mirror_z = flag("spline.mirror.z");
  flag("spline.inversion");  // validated; the point order is normalised by Profile
  const auto [unit, unit_line] = required("spline.units.len.f");
  if (!(unit > 0.0) || !std::isfinite(unit)) {
    throw_input_error(
        {path, unit_line, "spline.units.len.f"},
        fmt::format("expected a positive length unit factor (file unit per m), got {}", unit));
  }

  std::vector<ProfilePoint> points;
  points.reserve(raw.size());
  for (const ProfilePoint& p : raw) {
    const double y = (mirror_y ? -p.y : p.y) / unit;
    const double z_down = (mirror_z ? -p.z : p.z) / unit;
    points.push_back({y, -z_down});  // SIMPACK z down -> profile frame z up
  }
  return Profile(want_type == 1.0 ? ProfileKind::kWheel : ProfileKind::kRail, std::move(points),
                 path, std::move(where));
}

Profile read_profile(const std::string& path, std::optional<ProfileKind> role) {
  const std::filesystem::path p(path);
  const std::string ext = p.extension().string();
  if (ext == ".prw" || ext == ".prr") return read_simpack_profile(path);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    throw_input_error({path}, "no such file (expected a profile file)");
  const std::string name = p.filename().string();
  if (!name.empty() && (name.front() == 'R' || name.front() == 'r')) {
    return read_two_column_profile(path, ProfileKind::kWheel);
  }
  if (!name.empty() && (name.front() == 'S' || name.front() == 's')) {
    return read_two_column_profile(path, ProfileKind::kRail);
  }
  if (role) return read_two_column_profile(path, *role);
  throw_input_error({path},
                    "expected a .prw/.prr file or a name starting with R (wheel) or S "
                    "(rail), got neither; give the kind explicitly (the option or key naming "
                    "the file, e.g. --wheel-left or wheel_profile, gives it)");
}

}  // namespace railval::simulation::contact
