#pragma once
// Profile readers. Files are in mm (two-column) or in the unit their header
// declares (SIMPACK); the returned Profile is in m in the frame of
// profile.hpp. Bad input throws railval::InputError naming file and line.

#include <optional>
#include <string>

#include "railval/simulation/contact/profile.hpp"

namespace railval::simulation::contact {

// Two columns "y z" in mm per line, blanks or tabs between, z up, negative y
// toward the track centre (the UIC 519 / EN 15302 files). Blank lines and
// lines starting with '#' or '%' are skipped; any other line must hold
// exactly two numbers.
Profile read_two_column_profile(const std::string& path, ProfileKind kind);

// SIMPACK .prw (wheel) / .prr (rail), header version 1. SIMPACK's profile z
// points down; the reader applies, in this order: mirror.y (y -> -y),
// mirror.z (z -> -z), units.len.f (file unit per m), then z -> -z to make z
// up. inversion only reverses the point order, which the Profile normalises
// anyway. Header type must match the extension (.prw = 1 wheel, .prr = 0
// rail). Non-zero shift.y/shift.z/rotate, active bounds (min < max),
// non-zero approx.smooth or point.dist.min are refused as unsupported rather
// than silently ignored. Lines starting with '!' are comments; a third
// column (weight) is allowed and ignored.
Profile read_simpack_profile(const std::string& path);

// Picks the reader: .prw/.prr -> SIMPACK (the header gives the kind);
// otherwise two-column with the kind from the file name's first letter (R =
// wheel, "Rad"; S = rail, "Schiene"). A two-column file whose name says
// neither takes `role`, the kind of the option or key that names it
// (--wheel-left, wheel_profile); without a role it is refused. A missing
// file is refused as "no such file" whatever its name.
Profile read_profile(const std::string& path, std::optional<ProfileKind> role = std::nullopt);

}  // namespace railval::simulation::contact
