// Model names, Kalker's linear theory, Shen-Hedrick-Elkins saturation and the
// dispatch (creep.hpp). Polach is in polach.cpp, FASTSIM in fastsim.cpp.
#include "railval/simulation/contact/creep.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace railval::simulation::contact {

CreepModel parse_creep_model(std::string_view name) {
  if (name == "kalker") return CreepModel::kKalkerLinear;
  if (name == "she") return CreepModel::kShenHedrickElkins;
  if (name == "polach") return CreepModel::kPolach;
  if (name == "fastsim") return CreepModel::kFastsim;
  throw std::invalid_argument("expected creep model kalker, she, polach or fastsim, got '" +
                              std::string(name) + "'");
}

std::string_view creep_model_name(CreepModel model) {
  switch (model) {
    case CreepModel::kKalkerLinear:
      return "kalker";
    case CreepModel::kShenHedrickElkins:
      return "she";
    case CreepModel::kPolach:
      return "polach";
    case CreepModel::kFastsim:
      return "fastsim";
  }
  return "?";
}

// Fx = -G a b C11 xi_x;  Fy = -G a b C22 xi_y - G (ab)^1.5 C23 phi (Kalker
// 1990). Mz = G (ab)^1.5 C23 xi_y - G (ab)^2 C33 phi needs
// C33, which kalker_coefficients.hpp does not have (no cited table), so Mz is
// left out rather than given half of it.
CreepForces kalker_linear_forces(const CreepPatch& patch, const Creepages& creepages) {
  CreepForces f;
  if (!(patch.normal_force > 0.0)) return f;  // no load, no contact patch
  const double ab = patch.semi_axis_x * patch.semi_axis_y;
  const double g_ab = patch.shear_modulus * ab;
  f.fx = -g_ab * patch.kalker.c11 * creepages.xi_x;
  f.fy = -g_ab * patch.kalker.c22 * creepages.xi_y -
         g_ab * std::sqrt(ab) * patch.kalker.c23 * creepages.spin;
  return f;
}

// Shen, Hedrick and Elkins (8th IAVSD, 1983), as they give it: the
// linear resultant |F| is replaced by mu N (u - u^2/3 + u^3/27), u = |F|/(mu N),
// for u < 3 and by mu N beyond (the cubic meets mu N there with zero slope),
// keeping the direction. F = 0 (no creepage) gives 0 without dividing by it;
// mu N = 0 (no load or no friction) gives 0: nothing can be transmitted.
// The linear spin moment is not saturated by the method, so no Mz either.
// Creepages whose linear force overflows (1e308) are far beyond u = 3: mu N
// along the direction of the creepages scaled down by their largest.
CreepForces shen_hedrick_elkins_forces(const CreepPatch& patch, const Creepages& creepages) {
  CreepForces f = kalker_linear_forces(patch, creepages);
  const double limit = patch.friction * patch.normal_force;  // mu N, N
  double linear = std::hypot(f.fx, f.fy);
  if (!std::isfinite(linear)) {
    const double largest =
        std::max({std::abs(creepages.xi_x), std::abs(creepages.xi_y), std::abs(creepages.spin)});
    f = kalker_linear_forces(
        patch, {creepages.xi_x / largest, creepages.xi_y / largest, creepages.spin / largest});
    linear = std::hypot(f.fx, f.fy);
    if (!(limit > 0.0) || linear == 0.0) return CreepForces{};
    f.fx *= limit / linear;
    f.fy *= limit / linear;
    return f;
  }
  if (!(limit > 0.0) || linear == 0.0) return CreepForces{};
  const double u = linear / limit;
  const double saturated = u < 3.0 ? limit * (u - u * u / 3.0 + u * u * u / 27.0) : limit;
  const double scale = saturated / linear;
  f.fx *= scale;
  f.fy *= scale;
  return f;
}

CreepForces creep_forces(CreepModel model, const CreepPatch& patch, const Creepages& creepages,
                         const PolachParameters& polach, const FastsimGrid& grid) {
  switch (model) {
    case CreepModel::kKalkerLinear:
      return kalker_linear_forces(patch, creepages);
    case CreepModel::kShenHedrickElkins:
      return shen_hedrick_elkins_forces(patch, creepages);
    case CreepModel::kPolach:
      return polach_forces(patch, creepages, polach);
    case CreepModel::kFastsim:
      return fastsim_forces(patch, creepages, grid);
  }
  return {};
}

}  // namespace railval::simulation::contact
