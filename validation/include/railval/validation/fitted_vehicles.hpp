#pragma once
// The vehicle parameters an identification fits (docs/formats.md
// "Identification setup", [[parameter]]): each a dotted key of a library
// vehicle file (parameter_registry.hpp) with bounds, set in one or several
// vehicle types (tied: the same damper in the loaded and the empty wagon).
// The runs' vehicle files are parsed once; a trial point's vehicle types are
// then built from those parameters with the trial values set, in memory, the
// derived quantities (static preloads, equilibrium) recomputed by
// build_vehicle_type, so an evaluation reads no file.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "railval/simulation/vehicle/model_library.hpp"
#include "railval/simulation/vehicle/parameter_registry.hpp"
#include "railval/validation/fit_solver.hpp"

namespace railval::validation {

struct FittedParameterSpec {
  std::string path;                   // "secondary.stiffness_N_per_m[2]", in the key's unit
  std::vector<std::string> vehicles;  // library names it is set in; empty: the one type that has it
  std::optional<double> start;        // empty: the library value
  double lower = 0, upper = 0;        // bounds [key unit], lower < upper
  std::optional<double> scale;        // empty: max(|start|, (upper - lower) / 10)
  double relative_step = 1e-3;        // finite-difference step / scale
  std::int64_t line = 0;              // of its [[parameter]] table (messages)
};

class FittedVehicles {
 public:
  // `files`: every vehicle file the runs build, parsed here once. Throws
  // InputError naming `setup_file`, the parameter's line and key for: a
  // vehicle name no run has; a path the vehicle's template lacks or that is
  // not a number (an array element without its [k], a profile); a path
  // without `vehicles` that several types have; bounds outside the key's
  // valid range; a start outside the bounds.
  FittedVehicles(std::vector<FittedParameterSpec> specs,
                 const std::vector<std::filesystem::path>& files,
                 const std::filesystem::path& setup_file);

  const std::vector<FittedParameterSpec>& specs() const { return specs_; }
  // The solver's parameters (name = path, or "path (A, B)" when tied).
  const std::vector<FitParameter>& fit_parameters() const { return fit_; }
  // The unit of parameter k's key ("N/m", "" for a dimensionless one).
  const std::string& unit(std::size_t k) const { return units_[k]; }
  // The vehicle types parameter k is set in.
  const std::vector<std::string>& vehicles_of(std::size_t k) const { return specs_[k].vehicles; }
  // Every type some parameter is set in, in first-named order.
  std::vector<std::string> fitted_types() const;

  // The parameters of type `name` with `values` (one per parameter) set.
  // Throws std::invalid_argument for a name not among the files.
  simulation::vehicle::VehicleParameters parameters_with(const std::string& name,
                                                         std::span<const double> values) const;
  // A loader (simulation::CaseOptions::loader) building every file of the
  // runs from its parsed parameters with `values` set. It refuses (throws
  // std::invalid_argument) a file it was not given and a case override of a
  // fitted key (the override would hide the fit).
  simulation::vehicle::VehicleTypeLoader loader(std::vector<double> values) const;

 private:
  std::vector<FittedParameterSpec> specs_;
  std::vector<FitParameter> fit_;
  std::vector<std::string> units_;
  std::map<std::string, simulation::vehicle::VehicleParameters> by_file_;  // canonical path ->
  std::map<std::string, std::string> file_of_;                             // type name -> key
};

// A variant vehicle file holding `values` (one per parameter of `fitted`
// set in type `name`): `based_on` the type's own file (relative to
// `out_file`'s folder), name `<name>-fitted`, the changed keys (an array
// key whole, its other elements as the base has them), a comment per key
// with the fitted value's standard error from `summary`.
std::string fitted_vehicle_toml(const FittedVehicles& fitted, const std::string& name,
                                const FitSummary& summary,
                                const std::filesystem::path& out_file);

}  // namespace railval::validation
