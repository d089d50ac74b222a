#pragma once
// Formations (the "modular" half of the circular-variable modular method):
// a string such as "HXD3 + 16*C70-loaded + 5*C70-empty + 23*C70-loaded",
// items joined by '+', each [N*]NAME with NAME a library vehicle name or a
// vehicle file (a path ending in .toml, relative to the case's folder), and
// the train model built from it: each vehicle type loaded once and shared,
// couplings from each vehicle's [couplers] table and the coupler library.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "railval/simulation/train/coupler_library.hpp"
#include "railval/simulation/train/train_model.hpp"
#include "railval/simulation/vehicle/model_library.hpp"

namespace railval::simulation::train {

struct FormationItem {
  std::size_t count = 1;
  std::string name;  // library name or vehicle file
};

// Parses a formation string; throws std::invalid_argument saying which
// item is wrong and why ("item 2 '0*C70': expected a count >= 1").
std::vector<FormationItem> parse_formation(std::string_view formation);

// A dotted-path parameter change for the vehicles at some positions
// (a case's [[vehicle_override]]).
struct PositionOverride {
  std::vector<std::size_t> positions;
  std::vector<std::pair<std::string, double>> parameters;  // path, SI value
};

struct TrainBuildOptions {
  std::filesystem::path library_dir;   // vehicle library
  std::filesystem::path couplers_dir;  // coupler library
  std::filesystem::path base_dir;      // where vehicle files of the formation are resolved
  vehicle::VehicleOverrides overrides;  // every vehicle's (a case's [contact], track support)
  std::vector<PositionOverride> position_overrides;
  vehicle::VehicleTypeLoader loader;  // empty: load_vehicle_type
};

// Builds the train; throws std::invalid_argument (unknown names: the message
// lists the library) or acquisition::InputError (bad files).
TrainModel build_train_model(std::string_view formation, const TrainBuildOptions& options,
                             vehicle::ContactTableCache& cache);

// A one-vehicle train of an already built vehicle type (no couplings).
TrainModel single_vehicle_train(std::shared_ptr<const vehicle::VehicleType> type);

}  // namespace railval::simulation::train
