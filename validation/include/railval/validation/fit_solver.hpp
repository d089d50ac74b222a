#pragma once
// The generic core of parameter identification: a bounded nonlinear least
// squares fit with Ceres Solver (Levenberg–Marquardt, DENSE_QR) of parameters
// whose residuals come from a caller's function evaluated at a *batch* of
// parameter points. It knows nothing of railways: the caller (the identify
// command) turns each point into simulations and each simulation into
// residuals normalised by a measurement standard deviation.
//
// - Finite-difference Jacobians: all n perturbed points (forward) or 2n
//   (central) in ONE call to the batch function, so the caller may run them in
//   parallel; the residuals of the last point are cached, so the base point of
//   a Jacobian is not evaluated twice.
// - Multi-start: the given start and starts - 1 Latin-hypercube points in the
//   bounds in one batch; the `refine` cheapest are refined (an optional
//   bounded Nelder–Mead stage, then Ceres); the lowest final cost wins.
// - At the optimum: the covariance (ceres::Covariance, DENSE_SVD) scaled by the
//   residual variance s^2, standard errors, correlations, and the
//   non-identifiable parameter combinations from the SVD of the
//   column-normalised Jacobian.
//
// Cost convention (Ceres): cost = 0.5 * sum_i rho(r_i^2), rho(s) = s without a
// robust loss. Ceres applies a LossFunction to a residual *block*'s squared
// norm; here all residuals form one block, so the loss is applied per residual
// inside the cost function instead (r~_i = sign(r_i) sqrt(rho(r_i^2)), whose
// squares sum to the robust cost exactly), with Ceres' own HuberLoss,
// SoftLOneLoss and CauchyLoss for rho.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace railval::validation {

struct FitParameter {
  std::string name;  // for messages and reports ("wedges.friction_coefficient"); unique, not empty
  double start = 0.0;  // in the parameter's own unit
  // Bounds in the parameter's unit: lower < upper, start within; infinite for none.
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  // Typical magnitude (> 0, parameter unit): the solver works in u = x / scale,
  // so that parameters of different units weigh alike in the trust region.
  double scale = 1.0;
  // Finite-difference step h = relative_step * scale (parameter unit), > 0. For
  // a non-smooth objective make it much larger than the objective's jumps.
  double relative_step = 1e-3;
};

// Residual vectors at a batch of points (point k: one value per parameter, in
// the parameters' units, within their bounds). Returns one vector per point,
// each of the fixed length `residual_count` given to fit_parameters. May
// evaluate the points in parallel. Throws on failure (the fit passes the
// exception on). A non-finite residual marks the point as failed (see
// fit_parameters).
using BatchResiduals =
    std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& points)>;

struct FitOptions {
  int max_iterations = 50;  // Ceres iterations per refined start, >= 1
  // Ceres' convergence tests (>= 0): |Δcost| / cost <= function_tolerance;
  // max-norm of the projected gradient (scaled units) <= gradient_tolerance;
  // |Δu| <= (|u| + parameter_tolerance) * parameter_tolerance.
  double function_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  // Forward: n points per Jacobian, error O(h). Central: 2n points, error
  // O(h^2) (at a bound a one-sided three-point formula, also O(h^2)).
  enum class Difference { kForward, kCentral } difference = Difference::kForward;
  // Robust loss rho applied to each residual (Ceres' loss functions).
  enum class Loss { kNone, kHuber, kSoftLOne, kCauchy } loss = Loss::kNone;
  double loss_scale = 1.0;  // the robust loss's scale a, in residual units (> 0)
  // 1: the given start only; N > 1: the given start + N - 1 Latin-hypercube
  // points in the bounds (every bound must then be finite).
  int starts = 1;
  // The gradient solver runs from this many of the best starts (by cost), 1..starts.
  int refine = 1;
  std::uint64_t seed = 1;  // of the Latin hypercube
  // > 0: a bounded Nelder–Mead stage of at most this many iterations before
  // Ceres, from each refined start (for objectives with small jumps).
  int derivative_free_iterations = 0;
  // A direction of the column-normalised Jacobian whose singular value is below
  // this fraction of the largest is reported non-identifiable: the data fix that
  // combination 1/ratio times less precisely than the best-fixed one. For two
  // parameters a ratio r is a correlation of the estimates of
  // (1 - r^2) / (1 + r^2): 1e-3 is |correlation| > 0.999998. In (0, 1).
  double identifiability_threshold = 1e-3;

  // "" when valid, else the first problem ("max_iterations: expected >= 1, got 0").
  std::string validate() const;
};

struct FitProgress {
  int start = 0;                // index into FitSummary::starts (0: the given start)
  std::string stage;            // "starts" (the start batch), "nelder-mead", "ceres"
  int iteration = 0;            // of the stage
  double cost = 0.0;            // the stage's best cost so far
  std::size_t evaluations = 0;  // points evaluated so far, all stages
};
using FitProgressFn = std::function<void(const FitProgress&)>;

struct ParameterEstimate {
  std::string name;
  double start = 0.0, estimate = 0.0;  // parameter unit
  double standard_error = 0.0;         // sqrt of the covariance diagonal; NaN when not computable
  double lower = 0.0, upper = 0.0;
  // At a bound: within 1e-6 * scale of it. Ceres projects steps onto the box,
  // so a bound that stops the fit is met exactly; the tolerance only absorbs
  // the rounding of u * scale. The covariance there is that of the
  // unconstrained problem and overstates how well the data fix the parameter.
  bool at_lower = false, at_upper = false;
};

struct NonIdentifiable {              // one near-null direction of the column-normalised Jacobian
  double singular_value_ratio = 0.0;  // sigma_k / sigma_max
  // Unit vector over the parameters in the column-normalised units (each
  // parameter scaled so that its Jacobian column has unit length), its largest
  // component positive.
  std::vector<double> combination;
  std::string text;  // "0.707 a - 0.707 b (sigma ratio 2.1e-09)"
};

struct StartResult {
  std::vector<double> start, estimate;  // parameter units (estimate = start when not refined)
  double initial_cost = 0.0, final_cost = 0.0;  // Ceres cost; +inf when the start failed
  int iterations = 0;                           // Ceres iterations (0 when not refined)
  int derivative_free_iterations = 0;           // Nelder–Mead iterations before Ceres
  bool refined = false;
  std::string termination;  // Ceres' termination, "not refined" or why the start failed
};

struct FitSummary {
  bool usable = false;  // Ceres returned a usable solution (Summary::IsSolutionUsable)
  std::vector<ParameterEstimate> parameters;
  // Parameter units; NaN-filled when not computable.
  Eigen::MatrixXd covariance, correlation;
  bool covariance_ok = false;
  std::string covariance_message;  // why not, when !covariance_ok
  std::size_t residuals = 0;
  // s^2 = 2 * final_cost / (residuals - parameters): the residuals' variance
  // at the optimum (NaN when residuals <= parameters). With residuals divided by
  // the right measurement std it is about 1; the covariance is scaled by it, so
  // a wrong assumed std does not bias the standard errors.
  double residual_variance = 0.0;
  // Ceres cost 0.5 * sum rho(r^2): final of the chosen start; initial at the given start.
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;           // Ceres iterations of the chosen start
  std::size_t evaluations = 0;  // points evaluated in all (every batch's size summed)
  std::size_t batches = 0;      // calls of the batch function
  // Of the chosen start's Ceres run (Summary::num_*_evaluations): evaluations
  // with a Jacobian, and of residuals only.
  int jacobian_evaluations = 0, residual_evaluations = 0;
  double wall_s = 0.0;
  int chosen_start = 0;  // index into starts
  // "CONVERGENCE: Function tolerance reached. |cost_change|/cost: ..." (Ceres'
  // TerminationTypeToString + Summary::message of the chosen start).
  std::string termination;
  std::string ceres_brief, ceres_full;  // Summary::BriefReport / FullReport of the chosen start
  std::vector<NonIdentifiable> non_identifiable;
  std::vector<StartResult> starts;

  // One line: usable, cost initial -> final, iterations, evaluations, warnings count.
  std::string brief() const;
  // Table of parameters, correlation matrix, starts and warnings.
  std::string full() const;
};

// Fits `parameters` so that the residual vectors (each of length
// residual_count) of `residuals` are least squares. Throws
// std::invalid_argument for invalid options or parameters (naming the
// parameter: "fit parameter 'k': start: expected within [0, 1], got 2").
//
// Failures of the batch function: a residual vector of the wrong length throws
// std::runtime_error ("fit: batch point 3: expected 120 residuals, got 119")
// wherever it happens; so does anything the batch function throws. A
// non-finite residual makes a point fail: a start that fails is not refined
// (all failing throws std::runtime_error); inside Ceres the cost function
// returns false, which Ceres treats as a rejected step (a trial point) or ends
// with FAILURE (the Jacobian of an accepted point); in Nelder–Mead the vertex
// costs +inf.
FitSummary fit_parameters(const std::vector<FitParameter>& parameters, std::size_t residual_count,
                          const BatchResiduals& residuals, const FitOptions& options,
                          const FitProgressFn& progress = {});

}  // namespace railval::validation
