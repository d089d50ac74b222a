// Complete elliptic integrals of the first and second kind, K(k) and E(k),
// by the arithmetic-geometric mean (AGM). Used by the Hertz ellipse solver.
#pragma once

namespace railval::simulation::contact {

// K(k), E(k) and the difference K - E for one modulus k (not the parameter
// m = k^2). K - E is returned separately because it is formed from the AGM
// series without cancellation, which the Hertz ratio needs near k = 0.
struct CompleteEllipticIntegrals {
  double k = 0.0;          // K(k) = int_0^{pi/2} dphi / sqrt(1 - k^2 sin^2 phi)
  double e = 0.0;          // E(k) = int_0^{pi/2} sqrt(1 - k^2 sin^2 phi) dphi
  double k_minus_e = 0.0;  // K(k) - E(k), accurate for small k
};

// Modulus k in [0, 1]; at k = 1, K is +infinity and E = 1. Throws
// std::invalid_argument outside [0, 1] or for NaN.
CompleteEllipticIntegrals complete_elliptic_integrals(double modulus);

// The same from the complementary modulus k' = sqrt(1 - k^2) in [0, 1]; keeps
// full precision for k close to 1 (k' small), e.g. a slender contact ellipse
// where k' is the ratio of its semi-axes.
CompleteEllipticIntegrals complete_elliptic_integrals_complementary(double complementary_modulus);

// Shorthands for K(k) and E(k).
double elliptic_k(double modulus);
double elliptic_e(double modulus);

}  // namespace railval::simulation::contact
