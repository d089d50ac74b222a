#pragma once
// RESULT.toml of `railval identify` (docs/formats.md "Identification
// result"): per parameter its start, estimate, standard error, bounds and
// whether it sits at a bound; the correlation matrix; the warnings of
// parameters the data cannot separate; cost before and after, per residual
// group too; iterations, evaluations, wall time and the solver's
// termination.

#include <string>
#include <vector>

#include "railval/validation/fit_solver.hpp"
#include "railval/validation/identification.hpp"

namespace railval::validation {

// A usable fit that stopped on one of Ceres' convergence tests (not on
// the iteration limit).
bool converged(const FitSummary& fit);

std::string identification_result_toml(const Identification& identification,
                                       const IdentificationOutcome& outcome);

// "wedges.friction_coefficient (C70-loaded, C70-empty)  0.3598 +- 0.0021 (start 0.3, [0.2, 0.5])"
// per parameter, with " at lower/upper bound" where it sits; then the warnings.
std::string estimates_text(const Identification& identification, const FitSummary& fit);

}  // namespace railval::validation
