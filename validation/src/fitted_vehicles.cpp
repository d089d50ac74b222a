#include "railval/validation/fitted_vehicles.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/toml_reader.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;
namespace sv = simulation::vehicle;

std::string canonical_key(const fs::path& file) { return fs::weakly_canonical(file).string(); }

bool names(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// "spring_nest.stiffness_N_per_m[3]" -> "spring_nest.stiffness_N_per_m".
std::string without_index(const std::string& path) {
  const std::size_t bracket = path.find('[');
  return bracket == std::string::npos ? path : path.substr(0, bracket);
}

const sv::ParameterInfo* find_info(const std::vector<sv::ParameterInfo>& infos,
                                   const std::string& path) {
  for (const sv::ParameterInfo& i : infos)
    if (i.path == path) return &i;
  return nullptr;
}

// The elements of an array key in the registry ("key[1]", "key[2]", ...).
std::size_t array_size(const std::vector<sv::ParameterInfo>& infos, const std::string& key) {
  std::size_t n = 0;
  for (const sv::ParameterInfo& i : infos)
    if (i.path.rfind(key + "[", 0) == 0) ++n;
  return n;
}

// What the file (or the base it is based on) holds at a dotted key that the
// registry does not know, for the message: "a string", "" when absent.
std::string non_numeric_kind(const fs::path& file, const std::string& key) {
  fs::path at = file;
  for (int depth = 0; depth < 5 && fs::is_regular_file(at); ++depth) {
    const toml::table t = acquisition::parse_toml_file(at, "vehicle file");
    if (const toml::node* n = t.at_path(key).node()) return std::string(acquisition::toml_type_name(*n));
    const auto base = t["based_on"].value<std::string>();
    if (!base) break;
    at = at.parent_path() / *base;
  }
  return {};
}

}  // namespace

FittedVehicles::FittedVehicles(std::vector<FittedParameterSpec> specs,
                               const std::vector<fs::path>& files, const fs::path& setup_file)
    : specs_(std::move(specs)) {
  std::vector<std::string> types;  // in the runs' order
  for (const fs::path& f : files) {
    const std::string key = canonical_key(f);
    if (by_file_.contains(key)) continue;
    sv::VehicleParameters p = sv::read_vehicle_parameters(f);
    file_of_[p.name] = key;
    types.push_back(p.name);
    by_file_.emplace(key, std::move(p));
  }
  const std::string setup = setup_file.string();
  for (FittedParameterSpec& s : specs_) {
    const auto refuse = [&](std::string_view key, const std::string& what) {
      throw_input_error({setup, s.line, fmt::format("parameter.{}", key)}, what);
    };
    if (types.empty())  // a setup of [[scalar]] targets without [[run]] tables
      refuse("vehicles", fmt::format("expected [[run]] tables whose cases name the vehicle types "
                                     "to set {} in, got no vehicle",
                                     s.path));
    if (s.vehicles.empty()) {
      for (const std::string& t : types)
        if (find_info(sv::list_parameters(by_file_.at(file_of_.at(t)).template_name), s.path))
          s.vehicles.push_back(t);
      if (s.vehicles.size() > 1)
        refuse("vehicles", fmt::format("'{}' is a key of several vehicle types of the runs ({}): "
                                       "expected vehicles = [...] naming those it is set in",
                                       s.path, fmt::join(s.vehicles, ", ")));
      if (s.vehicles.empty()) s.vehicles.push_back(types.front());  // its message below
    }
    const sv::ParameterInfo* info = nullptr;
    std::string unit;
    double library_value = 0;
    for (const std::string& v : s.vehicles) {
      if (!file_of_.contains(v))
        refuse("vehicles", fmt::format("expected a vehicle type of the runs ({}), got '{}'",
                                       fmt::join(types, ", "), v));
      const sv::VehicleParameters& p = by_file_.at(file_of_.at(v));
      const std::vector<sv::ParameterInfo> infos = sv::list_parameters(p.template_name);
      info = find_info(infos, s.path);
      if (info == nullptr) {
        const std::string key = without_index(s.path);
        if (const std::size_t n = array_size(infos, key); n > 0 && key == s.path)
          refuse("path", fmt::format("{} ({}) is an array of {}: expected one element, {}[1] to "
                                     "{}[{}]",
                                     key, p.file.string(), n, key, key, n));
        // A key the registry has (an array indexed past its end, a scalar
        // given an index) is numeric: the registry's message below says why.
        const bool numeric = array_size(infos, key) > 0 || find_info(infos, key) != nullptr;
        if (const std::string kind = numeric ? "" : non_numeric_kind(p.file, key); !kind.empty())
          refuse("path", fmt::format("expected a numeric key, got {} = {} in {}", key, kind,
                                     p.file.string()));
        try {
          sv::get_parameter(p, s.path);
        } catch (const std::invalid_argument& e) {
          refuse("path", fmt::format("{} (vehicle {}, {})", e.what(), v, p.file.string()));
        }
      }
      if (v == s.vehicles.front()) library_value = sv::get_parameter(p, s.path);
      unit = info->unit;
      for (const auto& [key, value] : {std::pair{"lower", s.lower}, std::pair{"upper", s.upper}})
        if (!info->range.contains(value))
          refuse(key, fmt::format("expected a bound inside the valid range of {} ({}): {} {}, "
                                  "got {}",
                                  s.path, p.file.string(), info->range.text(), unit, value));
    }
    if (!(s.lower < s.upper))
      refuse("upper", fmt::format("expected upper > lower ({}), got {}", s.lower, s.upper));
    const double start = s.start.value_or(library_value);
    if (!(start >= s.lower && start <= s.upper))
      refuse(s.start ? "start" : "lower",
             fmt::format("expected the start {}{} within [{}, {}]", start,
                         s.start ? "" : " (the library value)", s.lower, s.upper));
    FitParameter f;
    f.name = s.vehicles.size() > 1 ? fmt::format("{} ({})", s.path, fmt::join(s.vehicles, ", "))
                                   : s.path;
    f.start = start;
    f.lower = s.lower;
    f.upper = s.upper;
    f.scale = s.scale.value_or(std::max(std::abs(start), 0.1 * (s.upper - s.lower)));
    f.relative_step = s.relative_step;
    fit_.push_back(std::move(f));
    units_.push_back(unit);
  }
}

std::vector<std::string> FittedVehicles::fitted_types() const {
  std::vector<std::string> out;
  for (const FittedParameterSpec& s : specs_)
    for (const std::string& v : s.vehicles)
      if (!names(out, v)) out.push_back(v);
  return out;
}

sv::VehicleParameters FittedVehicles::parameters_with(const std::string& name,
                                                      std::span<const double> values) const {
  const auto file = file_of_.find(name);
  if (file == file_of_.end())
    throw std::invalid_argument(fmt::format("vehicle type '{}' is not among the runs' vehicles", name));
  sv::VehicleParameters p = by_file_.at(file->second);
  for (std::size_t k = 0; k < specs_.size(); ++k)
    if (names(specs_[k].vehicles, p.name)) sv::set_parameter(p, specs_[k].path, values[k]);
  return p;
}

sv::VehicleTypeLoader FittedVehicles::loader(std::vector<double> values) const {
  return [this, values = std::move(values)](const fs::path& file, sv::ContactTableCache& cache,
                                            const sv::VehicleOverrides& overrides) {
    const auto found = by_file_.find(canonical_key(file));
    if (found == by_file_.end())
      throw std::invalid_argument(
          fmt::format("vehicle file {} is not among the identification's runs", file.string()));
    for (const auto& [path, value] : overrides.parameters)
      for (const FittedParameterSpec& s : specs_)
        if (s.path == path && names(s.vehicles, found->second.name))
          throw std::invalid_argument(fmt::format(
              "the case overrides {} of {}, a fitted parameter: remove the override", path,
              found->second.name));
    return sv::build_vehicle_type(parameters_with(found->second.name, values), cache, overrides);
  };
}

std::string fitted_vehicle_toml(const FittedVehicles& fitted, const std::string& name,
                                const FitSummary& summary, const fs::path& out_file) {
  std::vector<double> values;
  for (const ParameterEstimate& e : summary.parameters) values.push_back(e.estimate);
  // The type with the estimates set (its file is the library's).
  const sv::VehicleParameters base = fitted.parameters_with(name, values);
  const fs::path folder = fs::absolute(out_file).parent_path();
  std::string out = fmt::format(
      "# {}: the library's {} with the values fitted by `railval identify`\n"
      "# (estimate +- one standard error, scaled by the residual variance).\n"
      "based_on = \"{}\"\nname = \"{}-fitted\"\ndescription = \"{} (fitted)\"\n",
      out_file.filename().string(), name,
      fs::relative(fs::absolute(base.file), folder).generic_string(), name,
      base.description);
  // Keys grouped by table, in the parameters' order.
  std::vector<std::string> tables;
  std::map<std::string, std::vector<std::size_t>> by_table;
  for (std::size_t k = 0; k < fitted.specs().size(); ++k) {
    if (!names(fitted.vehicles_of(k), name)) continue;
    const std::string key = without_index(fitted.specs()[k].path);
    const std::string table = key.substr(0, key.rfind('.'));
    if (!by_table.contains(table)) tables.push_back(table);
    by_table[table].push_back(k);
  }
  const std::vector<sv::ParameterInfo> infos = sv::list_parameters(base.template_name);
  for (const std::string& table : tables) {
    out += fmt::format("\n[{}]\n", table);
    std::vector<std::string> written;
    for (const std::size_t k : by_table[table]) {
      const std::string key = without_index(fitted.specs()[k].path);
      const std::string comment = fmt::format(
          "{} = {:.6g} +- {:.3g} {} (start {:.6g}, bounds [{:.6g}, {:.6g}]{})",
          fitted.specs()[k].path, summary.parameters[k].estimate,
          summary.parameters[k].standard_error, fitted.unit(k), summary.parameters[k].start,
          summary.parameters[k].lower, summary.parameters[k].upper,
          summary.parameters[k].at_lower || summary.parameters[k].at_upper ? ", at a bound" : "");
      if (names(written, key)) {
        out += fmt::format("# and {}\n", comment);
        continue;
      }
      written.push_back(key);
      out += fmt::format("# {}\n", comment);
      const std::string leaf = key.substr(key.rfind('.') + 1);
      if (const std::size_t n = array_size(infos, key); n > 0) {
        std::vector<std::string> elements;
        for (std::size_t i = 1; i <= n; ++i)
          elements.push_back(fmt::format("{}", sv::get_parameter(base, fmt::format("{}[{}]", key, i))));
        out += fmt::format("{} = [{}]\n", leaf, fmt::join(elements, ", "));
      } else {
        out += fmt::format("{} = {}\n", leaf, sv::get_parameter(base, key));
      }
    }
  }
  return out;
}

}  // namespace railval::validation
