#pragma once
// One vehicle of a train record as a single-vehicle record, the form a
// field test of that vehicle has (docs/formats.md "Train record"):
// V<i>.W1.L.P_kN becomes W1.L.P_kN, V<i>.distance_m (vehicle 0: also
// distance_m) becomes distance_m, and the attributes V<i>.vehicle,
// V<i>.mass_kg, V<i>.static_axle_load_kN become vehicle, mass_kg,
// static_axle_load_kN. Other vehicles' and the couplers' channels are
// left out. The file form streams the record and keeps only those columns.

#include <filesystem>
#include <optional>

#include "railval/acquisition/record.hpp"

namespace railval::validation {

// Throws InputError naming `source` when the record has no channels of vehicle `position`.
acquisition::Record vehicle_record(const acquisition::Record& train, int position,
                                   const std::string& source);
acquisition::Record read_vehicle_record(const std::filesystem::path& train_record, int position);

// The static axle load the record carries (attribute static_axle_load_kN) [kN].
std::optional<double> record_static_axle_load_kN(const acquisition::RecordHeader& header);

}  // namespace railval::validation
