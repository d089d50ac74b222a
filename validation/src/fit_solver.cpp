#include "railval/validation/fit_solver.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <numeric>
#include <set>
#include <stdexcept>

#include "railval/validation/latin_hypercube.hpp"

namespace railval::validation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A parameter within this many scales of a bound is reported at it (header).
constexpr double kAtBoundTolerance = 1e-6;
// Nelder–Mead's initial simplex: each edge this fraction of the parameter's box
// width, or of its scale when the box is not finite.
constexpr double kSimplexFraction = 0.1;

// --- The batch function with its checks and counts ---------------------------

// One evaluated point: its raw residuals, whether they are all finite, and the
// robust cost 0.5 * sum rho(r_i^2).
struct Evaluated {
  std::vector<double> raw;
  bool finite = false;
  double cost = kInf;
};

class Evaluator {
 public:
  Evaluator(const std::vector<FitParameter>& parameters, std::size_t residual_count,
            const BatchResiduals& fn, const FitOptions& options)
      : parameters_(parameters), m_(residual_count), fn_(fn) {
    switch (options.loss) {
      case FitOptions::Loss::kNone:
        break;
      case FitOptions::Loss::kHuber:
        loss_ = std::make_unique<ceres::HuberLoss>(options.loss_scale);
        break;
      case FitOptions::Loss::kSoftLOne:
        loss_ = std::make_unique<ceres::SoftLOneLoss>(options.loss_scale);
        break;
      case FitOptions::Loss::kCauchy:
        loss_ = std::make_unique<ceres::CauchyLoss>(options.loss_scale);
        break;
    }
    const std::size_t n = parameters.size();
    lower_u_.resize(static_cast<Eigen::Index>(n));
    upper_u_.resize(static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) {
      lower_u_[static_cast<Eigen::Index>(j)] = parameters[j].lower / parameters[j].scale;
      upper_u_[static_cast<Eigen::Index>(j)] = parameters[j].upper / parameters[j].scale;
    }
  }

  std::size_t parameter_count() const { return parameters_.size(); }
  std::size_t residual_count() const { return m_; }
  const FitParameter& parameter(std::size_t j) const { return parameters_[j]; }
  const Eigen::VectorXd& lower_u() const { return lower_u_; }
  const Eigen::VectorXd& upper_u() const { return upper_u_; }

  // Parameter units of a scaled point, clamped to the bounds (u * scale may
  // round just outside them).
  std::vector<double> to_x(const Eigen::VectorXd& u) const {
    std::vector<double> x(parameters_.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const FitParameter& p = parameters_[j];
      x[j] = std::clamp(u[static_cast<Eigen::Index>(j)] * p.scale, p.lower, p.upper);
    }
    return x;
  }
  Eigen::VectorXd to_u(const std::vector<double>& x) const {
    Eigen::VectorXd u(static_cast<Eigen::Index>(x.size()));
    for (std::size_t j = 0; j < x.size(); ++j) {
      u[static_cast<Eigen::Index>(j)] = x[j] / parameters_[j].scale;
    }
    return u;
  }
  Eigen::VectorXd project(Eigen::VectorXd u) const {
    return u.cwiseMax(lower_u_).cwiseMin(upper_u_);
  }

  // All points in one call of the batch function. A wrong-length vector throws.
  std::vector<Evaluated> evaluate(const std::vector<Eigen::VectorXd>& points_u) {
    std::vector<std::vector<double>> points;
    points.reserve(points_u.size());
    for (const Eigen::VectorXd& u : points_u) points.push_back(to_x(u));
    std::vector<std::vector<double>> raw = fn_(points);
    ++batches_;
    evaluations_ += points.size();
    if (raw.size() != points.size()) {
      throw std::runtime_error(
          fmt::format("fit: batch of {} points: expected {} residual vectors, got {}",
                      points.size(), points.size(), raw.size()));
    }
    std::vector<Evaluated> out(raw.size());
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k].size() != m_) {
        throw std::runtime_error(fmt::format("fit: batch point {}: expected {} residuals, got {}",
                                             k, m_, raw[k].size()));
      }
      out[k].finite =
          std::all_of(raw[k].begin(), raw[k].end(), [](double r) { return std::isfinite(r); });
      out[k].cost = out[k].finite ? cost(raw[k]) : kInf;
      out[k].raw = std::move(raw[k]);
    }
    return out;
  }

  // rho(s) and rho'(s) of the loss at s = r^2 (rho = s without one).
  void rho(double s, double out[3]) const {
    if (loss_) {
      loss_->Evaluate(s, out);
    } else {
      out[0] = s;
      out[1] = 1.0;
      out[2] = 0.0;
    }
  }
  double cost(const std::vector<double>& raw) const {
    double sum = 0.0;
    double r3[3];
    for (double r : raw) {
      rho(r * r, r3);
      sum += r3[0];
    }
    return 0.5 * sum;
  }
  // The transformed residual r~ = sign(r) sqrt(rho(r^2)) (0.5 r~^2 sums to the
  // robust cost) and its derivative dr~/dr = rho'(r^2) |r| / sqrt(rho(r^2)),
  // which tends to rho'(0) = 1 as r -> 0.
  void transform(double r, double& transformed, double& derivative) const {
    if (!loss_) {
      transformed = r;
      derivative = 1.0;
      return;
    }
    double r3[3];
    rho(r * r, r3);
    if (r3[0] <= 0.0) {
      transformed = 0.0;
      derivative = r3[1];
      return;
    }
    const double root = std::sqrt(r3[0]);
    transformed = std::copysign(root, r);
    derivative = r3[1] * std::abs(r) / root;
  }

  std::size_t evaluations() const { return evaluations_; }
  std::size_t batches() const { return batches_; }

 private:
  const std::vector<FitParameter>& parameters_;
  std::size_t m_;
  const BatchResiduals& fn_;
  std::unique_ptr<ceres::LossFunction> loss_;
  Eigen::VectorXd lower_u_, upper_u_;
  std::size_t evaluations_ = 0, batches_ = 0;
};

// --- The Ceres cost function: one residual block, one parameter block (u) ---

class BatchCost final : public ceres::CostFunction {
 public:
  BatchCost(Evaluator& evaluator, FitOptions::Difference difference)
      : evaluator_(evaluator), difference_(difference) {
    set_num_residuals(static_cast<int>(evaluator.residual_count()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(evaluator.parameter_count()));
  }

  // The residuals of u are known (the start batch, Nelder–Mead's best vertex).
  void prime(const Eigen::VectorXd& u, const Evaluated& e) const {
    point_.valid = true;
    point_.u = u;
    point_.value = e;
  }

  // Ceres' evaluation at u: the transformed residuals r~ and, when asked, their
  // Jacobian d r~ / d u (row-major, m x n), from the cache when u is its point.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (error_) return false;  // a failure already recorded: the callback aborts Ceres
    try {
      const Eigen::Index n = static_cast<Eigen::Index>(evaluator_.parameter_count());
      const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
      const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
      const Evaluated* base = ensure(u, want_jacobian);
      if (base == nullptr) return false;
      const std::size_t m = evaluator_.residual_count();
      for (std::size_t i = 0; i < m; ++i) {
        double t = 0.0, d = 0.0;
        evaluator_.transform(base->raw[i], t, d);
        if (residuals != nullptr) residuals[i] = t;
        if (want_jacobian) {
          for (Eigen::Index j = 0; j < n; ++j) {
            jacobians[0][static_cast<Eigen::Index>(i) * n + j] =
                d * jacobian_(static_cast<Eigen::Index>(i), j);
          }
        }
      }
      return true;
    } catch (...) {
      // Never let an exception cross Ceres: keep it, fail this evaluation,
      // abort at the next iteration callback, rethrow after Solve.
      error_ = std::current_exception();
      return false;
    }
  }

  // At u (cached or computed): the transformed residuals' Jacobian d r~ / d u
  // and gradient J~^T r~ of the cost; false when a point failed.
  bool linearise(const Eigen::VectorXd& u, Eigen::MatrixXd& jacobian,
                 Eigen::VectorXd& gradient) const {
    const Evaluated* base = ensure(u, true);
    if (base == nullptr) return false;
    jacobian = jacobian_;
    Eigen::VectorXd r(jacobian.rows());
    for (Eigen::Index i = 0; i < jacobian.rows(); ++i) {
      double d = 0.0;
      evaluator_.transform(base->raw[static_cast<std::size_t>(i)], r[i], d);
      jacobian.row(i) *= d;
    }
    gradient = jacobian.transpose() * r;
    return true;
  }

  // The gradient J~^T r~ at u when its Jacobian is cached (no evaluation).
  bool cached_gradient(const Eigen::VectorXd& u, Eigen::VectorXd& gradient) const {
    if (!jacobian_point_.at(u)) return false;
    Eigen::MatrixXd jacobian;
    return linearise(u, jacobian, gradient);
  }

  const std::exception_ptr& error() const { return error_; }

 private:
  struct Slot {
    bool valid = false;
    Eigen::VectorXd u;
    Evaluated value;
    bool at(const Eigen::VectorXd& v) const { return valid && u.size() == v.size() && u == v; }
  };

  // u's residuals (with its Jacobian in jacobian_ when asked), the base point
  // and all perturbed points in one batch; nullptr when a point fails. Two
  // slots: the last point evaluated (a trial point Ceres may reject, then ask
  // its Jacobian if it accepts it) and the last point with a Jacobian (where
  // Ceres stands, and where the covariance is wanted when it stops).
  const Evaluated* ensure(const Eigen::VectorXd& u, bool want_jacobian) const {
    if (jacobian_point_.at(u)) return &jacobian_point_.value;
    const bool base_known = point_.at(u);
    if (base_known && !point_.value.finite) return nullptr;
    if (base_known && !want_jacobian) return &point_.value;

    std::vector<Eigen::VectorXd> points;
    if (!base_known) points.push_back(u);
    const std::size_t base_index = points.size();
    std::vector<double> step(static_cast<std::size_t>(u.size()));
    std::vector<bool> one_sided(static_cast<std::size_t>(u.size()), false);
    if (want_jacobian) add_perturbed(u, points, step, one_sided);
    std::vector<Evaluated> values = evaluator_.evaluate(points);
    if (!base_known) {
      point_.valid = true;
      point_.u = u;
      point_.value = std::move(values[0]);
    }
    if (!point_.value.finite) return nullptr;
    if (!want_jacobian) return &point_.value;

    const std::vector<double>& f0 = point_.value.raw;
    const Eigen::Index m = static_cast<Eigen::Index>(evaluator_.residual_count());
    Eigen::MatrixXd jacobian(m, u.size());
    const bool central = difference_ == FitOptions::Difference::kCentral;
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      const std::size_t jj = static_cast<std::size_t>(j);
      const std::size_t k = base_index + (central ? 2 * jj : jj);
      if (!values[k].finite || (central && !values[k + 1].finite)) return nullptr;
      const double h = step[jj];
      for (Eigen::Index i = 0; i < m; ++i) {
        const std::size_t ii = static_cast<std::size_t>(i);
        const double f1 = values[k].raw[ii];
        if (!central) {
          jacobian(i, j) = (f1 - f0[ii]) / h;
        } else if (!one_sided[jj]) {
          jacobian(i, j) = (f1 - values[k + 1].raw[ii]) / (2.0 * h);  // points u + h, u - h
        } else {
          // Points u + h, u + 2h (h may be negative): the one-sided
          // second-order formula f' = (-3 f0 + 4 f1 - f2) / (2h).
          jacobian(i, j) = (-3.0 * f0[ii] + 4.0 * f1 - values[k + 1].raw[ii]) / (2.0 * h);
        }
      }
    }
    jacobian_ = std::move(jacobian);
    jacobian_point_ = point_;
    return &jacobian_point_.value;
  }

  // The perturbed points of u's Jacobian, appended in parameter order (central:
  // two per parameter). step[j] is the step actually taken in u (negative when
  // stepping backwards from the upper bound), after rounding.
  void add_perturbed(const Eigen::VectorXd& u, std::vector<Eigen::VectorXd>& points,
                     std::vector<double>& step, std::vector<bool>& one_sided) const {
    const bool central = difference_ == FitOptions::Difference::kCentral;
    const Eigen::VectorXd& lo = evaluator_.lower_u();
    const Eigen::VectorXd& hi = evaluator_.upper_u();
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      const std::size_t jj = static_cast<std::size_t>(j);
      // h = relative_step * scale in parameter units is relative_step in u; at
      // most a half (forward) or a quarter (central) of the box, so that the
      // points fit in it.
      double h = evaluator_.parameter(jj).relative_step;
      const double width = hi[j] - lo[j];
      h = std::min(h, central ? width / 4.0 : width / 2.0);
      Eigen::VectorXd p = u;
      if (!central) {
        p[j] = u[j] + h <= hi[j] ? u[j] + h : u[j] - h;
        step[jj] = p[j] - u[j];  // the step as represented (Dennis & Schnabel 1996, 5.4)
        points.push_back(p);
      } else if (u[j] - h >= lo[j] && u[j] + h <= hi[j]) {
        p[j] = u[j] + h;
        step[jj] = p[j] - u[j];
        points.push_back(p);
        p[j] = u[j] - step[jj];
        points.push_back(p);
      } else {
        p[j] = u[j] + (u[j] + 2.0 * h <= hi[j] ? h : -h);
        step[jj] = p[j] - u[j];
        one_sided[jj] = true;
        points.push_back(p);
        p[j] = u[j] + 2.0 * step[jj];
        points.push_back(p);
      }
    }
  }

  Evaluator& evaluator_;
  FitOptions::Difference difference_;
  mutable Slot point_, jacobian_point_;
  mutable Eigen::MatrixXd jacobian_;  // raw d r / d u at jacobian_point_
  mutable std::exception_ptr error_;
};

// Progress for the caller, the abort after a batch failure, and the early end
// of a run stalled at a bound (see refine_with_active_set): when a free
// parameter sits at a bound with the cost gradient pointing out of the box at
// two consecutive iterations, the run ends (USER_SUCCESS) and the active set
// holds it. Uses only a Jacobian already cached at the current point, so it
// never causes an evaluation.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  // offset: the iterations of earlier active-set runs of the same start; u:
  // the parameter block (Solver::Options::update_state_every_iteration).
  ProgressCallback(const BatchCost& cost, const Evaluator& evaluator, const FitProgressFn& fn,
                   int start, int offset, const double* u, const std::vector<int>& held)
      : cost_(cost),
        evaluator_(evaluator),
        fn_(fn),
        start_(start),
        offset_(offset),
        u_(u),
        held_(held) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (cost_.error()) return ceres::SOLVER_ABORT;
    if (fn_) {
      fn_(FitProgress{start_, "ceres", offset_ + s.iteration, s.cost, evaluator_.evaluations()});
    }
    const Eigen::Index n = static_cast<Eigen::Index>(evaluator_.parameter_count());
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(u_, n);
    Eigen::VectorXd gradient;
    if (!cost_.cached_gradient(u, gradient)) {
      stalled_ = 0;
      return ceres::SOLVER_CONTINUE;
    }
    bool pressing = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (std::find(held_.begin(), held_.end(), static_cast<int>(j)) != held_.end()) continue;
      const bool at_lower = u[j] - evaluator_.lower_u()[j] <= kAtBoundTolerance;
      const bool at_upper = evaluator_.upper_u()[j] - u[j] <= kAtBoundTolerance;
      pressing = pressing || (at_lower && gradient[j] > 0.0) || (at_upper && gradient[j] < 0.0);
    }
    stalled_ = pressing ? stalled_ + 1 : 0;
    return stalled_ >= 2 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const BatchCost& cost_;
  const Evaluator& evaluator_;
  const FitProgressFn& fn_;
  int start_, offset_;
  const double* u_;
  const std::vector<int>& held_;
  int stalled_ = 0;
};

// --- Nelder–Mead, bounded by projection onto the box -------------------------

struct Vertex {
  Eigen::VectorXd u;
  Evaluated value;
};

// Lagarias, Reeds, Wright & Wright 1998 (SIAM J. Optim. 9:112–147), standard
// coefficients: reflection 1, expansion 2, contraction 1/2, shrink 1/2. Every
// trial point is projected onto the box. The initial simplex's n new vertices
// and a shrink's n new vertices are each one batch. Stops after max_iterations
// or when the costs of all vertices are within function_tolerance (relative) of
// the best and the simplex within parameter_tolerance of it.
Vertex nelder_mead(Evaluator& ev, Vertex start, int max_iterations, const FitOptions& options,
                   const FitProgressFn& progress, int start_index, int& iterations) {
  const Eigen::Index n = start.u.size();
  std::vector<Vertex> simplex;
  simplex.push_back(std::move(start));
  {
    std::vector<Eigen::VectorXd> points;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double width = ev.upper_u()[j] - ev.lower_u()[j];
      const double edge = kSimplexFraction * (std::isfinite(width) ? width : 1.0);
      Eigen::VectorXd p = simplex[0].u;
      p[j] = p[j] + edge <= ev.upper_u()[j] ? p[j] + edge : p[j] - edge;
      points.push_back(ev.project(p));
    }
    std::vector<Evaluated> values = ev.evaluate(points);
    for (Eigen::Index j = 0; j < n; ++j) {
      simplex.push_back(Vertex{points[static_cast<std::size_t>(j)],
                               std::move(values[static_cast<std::size_t>(j)])});
    }
  }
  const auto by_cost = [](const Vertex& a, const Vertex& b) { return a.value.cost < b.value.cost; };
  const auto eval1 = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd p = ev.project(u);
    std::vector<Evaluated> v = ev.evaluate({p});
    return Vertex{std::move(p), std::move(v[0])};
  };

  iterations = 0;
  std::stable_sort(simplex.begin(), simplex.end(), by_cost);
  while (iterations < max_iterations) {
    const Vertex& best = simplex.front();
    double cost_spread = 0.0, size = 0.0;
    for (const Vertex& v : simplex) {
      cost_spread = std::max(cost_spread, v.value.cost - best.value.cost);
      size = std::max(size, (v.u - best.u).cwiseAbs().maxCoeff());
    }
    if (std::isfinite(best.value.cost) &&
        cost_spread <= options.function_tolerance * best.value.cost &&
        size <= (best.u.cwiseAbs().maxCoeff() + options.parameter_tolerance) *
                    options.parameter_tolerance) {
      break;
    }
    ++iterations;

    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(n);
    for (Eigen::Index k = 0; k < n; ++k) centroid += simplex[static_cast<std::size_t>(k)].u;
    centroid /= static_cast<double>(n);
    Vertex& worst = simplex.back();
    const double f_best = simplex.front().value.cost;
    const double f_second_worst = simplex[static_cast<std::size_t>(n) - 1].value.cost;

    Vertex reflected = eval1(centroid + (centroid - worst.u));
    bool shrink = false;
    if (reflected.value.cost < f_best) {
      Vertex expanded = eval1(centroid + 2.0 * (centroid - worst.u));
      worst =
          expanded.value.cost < reflected.value.cost ? std::move(expanded) : std::move(reflected);
    } else if (reflected.value.cost < f_second_worst) {
      worst = std::move(reflected);
    } else if (reflected.value.cost < worst.value.cost) {
      Vertex outside = eval1(centroid + 0.5 * (reflected.u - centroid));
      if (outside.value.cost <= reflected.value.cost) {
        worst = std::move(outside);
      } else {
        shrink = true;
      }
    } else {
      Vertex inside = eval1(centroid + 0.5 * (worst.u - centroid));
      if (inside.value.cost < worst.value.cost) {
        worst = std::move(inside);
      } else {
        shrink = true;
      }
    }
    if (shrink) {
      std::vector<Eigen::VectorXd> points;
      for (std::size_t k = 1; k < simplex.size(); ++k) {
        points.push_back(ev.project(simplex[0].u + 0.5 * (simplex[k].u - simplex[0].u)));
      }
      std::vector<Evaluated> values = ev.evaluate(points);
      for (std::size_t k = 1; k < simplex.size(); ++k) {
        simplex[k] = Vertex{points[k - 1], std::move(values[k - 1])};
      }
    }
    std::stable_sort(simplex.begin(), simplex.end(), by_cost);
    if (progress) {
      progress(FitProgress{start_index, "nelder-mead", iterations, simplex.front().value.cost,
                           ev.evaluations()});
    }
  }
  return std::move(simplex.front());
}

// --- One refined start ---------------------------------------------------------

struct Refinement {
  int start_index = 0;
  std::unique_ptr<BatchCost> cost;
  std::vector<double> u;           // the parameter block Ceres works on (stable storage)
  ceres::Solver::Summary summary;  // of the last pass
  int iterations = 0, jacobian_evaluations = 0, residual_evaluations = 0;  // all passes
  int passes = 0;
  std::vector<int> held;  // parameters held at a bound in the last pass
};

// One Ceres run from r.u with the parameters `held` constant (a
// SubsetManifold), the others free within their bounds.
void solve_pass(Refinement& r, const Evaluator& ev, const ceres::Solver::Options& solver,
                const std::vector<int>& held, const FitProgressFn& progress) {
  const std::size_t n = ev.parameter_count();
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(r.cost.get(), nullptr, r.u.data());
  for (std::size_t j = 0; j < n; ++j) {
    const int jj = static_cast<int>(j);
    const Eigen::Index je = static_cast<Eigen::Index>(j);
    if (std::isfinite(ev.lower_u()[je]))
      problem.SetParameterLowerBound(r.u.data(), jj, ev.lower_u()[je]);
    if (std::isfinite(ev.upper_u()[je]))
      problem.SetParameterUpperBound(r.u.data(), jj, ev.upper_u()[je]);
  }
  if (!held.empty()) {
    problem.SetManifold(r.u.data(), new ceres::SubsetManifold(static_cast<int>(n), held));
  }
  ProgressCallback callback(*r.cost, ev, progress, r.start_index, r.iterations, r.u.data(), held);
  ceres::Solver::Options run = solver;
  run.update_state_every_iteration = true;  // the callback reads r.u
  run.callbacks.push_back(&callback);
  ceres::Solve(run, &problem, &r.summary);
  if (r.cost->error()) std::rethrow_exception(r.cost->error());
  ++r.passes;
  r.iterations += r.summary.num_successful_steps + r.summary.num_unsuccessful_steps;
  r.jacobian_evaluations += r.summary.num_jacobian_evaluations;
  r.residual_evaluations += r.summary.num_residual_evaluations;
  r.held = held;
}

// Ceres' LM meets a bound by projecting its steps onto the box; a parameter
// held there by the projection still moves the step of the parameters it is
// correlated with, and the run can stall short of the constrained optimum (it
// ends on the parameter tolerance with the other parameters off). So: an
// active set. After a run, every parameter at a bound (within
// kAtBoundTolerance in u) whose cost gradient points out of the box is held
// there and the others are solved again; one held whose gradient points back
// in is released. A run stalled at a bound is ended early by the callback
// (ProgressCallback) rather than spending its iterations there. Stops when the set repeats (the KKT
// conditions hold to the gradient's accuracy), after at most 2n + 1 runs.
void refine_with_active_set(Refinement& r, Evaluator& ev, const ceres::Solver::Options& solver,
                            const FitProgressFn& progress) {
  const std::size_t n = ev.parameter_count();
  const Eigen::Index ni = static_cast<Eigen::Index>(n);
  std::vector<int> held;
  for (std::size_t pass = 0; pass <= 2 * n; ++pass) {
    if (held.size() == n) break;  // everything at a bound: nothing left to solve
    solve_pass(r, ev, solver, held, progress);
    if (!r.summary.IsSolutionUsable()) break;
    Eigen::MatrixXd jacobian;
    Eigen::VectorXd gradient;
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(r.u.data(), ni);
    if (!r.cost->linearise(u, jacobian, gradient)) break;
    std::vector<int> next;
    for (Eigen::Index j = 0; j < ni; ++j) {
      const bool at_lower = u[j] - ev.lower_u()[j] <= kAtBoundTolerance;
      const bool at_upper = ev.upper_u()[j] - u[j] <= kAtBoundTolerance;
      if ((at_lower && gradient[j] > 0.0) || (at_upper && gradient[j] < 0.0)) {
        next.push_back(static_cast<int>(j));
        r.u[static_cast<std::size_t>(j)] = at_lower ? ev.lower_u()[j] : ev.upper_u()[j];
      }
    }
    if (next == held) break;
    held = std::move(next);
  }
}

std::string check_parameters(const std::vector<FitParameter>& parameters,
                             std::size_t residual_count, const FitOptions& options) {
  if (parameters.empty()) return "fit: parameters: expected at least one, got none";
  if (residual_count == 0) return "fit: residual_count: expected >= 1, got 0";
  std::set<std::string> names;
  for (const FitParameter& p : parameters) {
    const std::string who = fmt::format("fit parameter '{}'", p.name);
    if (p.name.empty()) return "fit parameter: name: expected a non-empty name, got \"\"";
    if (!names.insert(p.name).second) return who + ": name: expected unique, got it twice";
    if (std::isnan(p.lower) || std::isnan(p.upper) || !(p.lower < p.upper)) {
      return fmt::format("{}: bounds: expected lower < upper, got [{}, {}]", who, p.lower, p.upper);
    }
    if (!std::isfinite(p.start) || p.start < p.lower || p.start > p.upper) {
      return fmt::format("{}: start: expected a finite value within [{}, {}], got {}", who, p.lower,
                         p.upper, p.start);
    }
    if (!std::isfinite(p.scale) || p.scale <= 0.0) {
      return fmt::format("{}: scale: expected a finite value > 0, got {}", who, p.scale);
    }
    if (!std::isfinite(p.relative_step) || p.relative_step <= 0.0) {
      return fmt::format("{}: relative_step: expected a finite value > 0, got {}", who,
                         p.relative_step);
    }
    if (options.starts > 1 && (!std::isfinite(p.lower) || !std::isfinite(p.upper))) {
      return fmt::format(
          "{}: bounds: expected finite bounds for a multi-start (starts = {}), got [{}, {}]", who,
          options.starts, p.lower, p.upper);
    }
  }
  return "";
}

std::string format_combination(const std::vector<FitParameter>& parameters,
                               const Eigen::VectorXd& v, double ratio) {
  std::string text;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    const double c = v[j];
    if (std::abs(c) < 5e-4) continue;  // prints as 0.000
    if (text.empty()) {
      text += fmt::format("{}{:.3f} {}", c < 0 ? "-" : "", std::abs(c),
                          parameters[static_cast<std::size_t>(j)].name);
    } else {
      text += fmt::format(" {} {:.3f} {}", c < 0 ? "-" : "+", std::abs(c),
                          parameters[static_cast<std::size_t>(j)].name);
    }
  }
  return text + fmt::format(" (sigma ratio {:.2g})", ratio);
}

}  // namespace

std::string FitOptions::validate() const {
  if (max_iterations < 1)
    return fmt::format("max_iterations: expected >= 1, got {}", max_iterations);
  const auto tolerance = [](const char* name, double v) -> std::string {
    if (!std::isfinite(v) || v < 0.0) {
      return fmt::format("{}: expected a finite value >= 0, got {}", name, v);
    }
    return "";
  };
  for (const auto& [name, v] : {std::pair{"function_tolerance", function_tolerance},
                                std::pair{"gradient_tolerance", gradient_tolerance},
                                std::pair{"parameter_tolerance", parameter_tolerance}}) {
    if (std::string e = tolerance(name, v); !e.empty()) return e;
  }
  if (!std::isfinite(loss_scale) || loss_scale <= 0.0) {
    return fmt::format("loss_scale: expected a finite value > 0, got {}", loss_scale);
  }
  if (starts < 1) return fmt::format("starts: expected >= 1, got {}", starts);
  if (refine < 1 || refine > starts) {
    return fmt::format("refine: expected within [1, starts = {}], got {}", starts, refine);
  }
  if (derivative_free_iterations < 0) {
    return fmt::format("derivative_free_iterations: expected >= 0, got {}",
                       derivative_free_iterations);
  }
  if (!(identifiability_threshold > 0.0 && identifiability_threshold < 1.0)) {
    return fmt::format("identifiability_threshold: expected within (0, 1), got {}",
                       identifiability_threshold);
  }
  return "";
}

FitSummary fit_parameters(const std::vector<FitParameter>& parameters, std::size_t residual_count,
                          const BatchResiduals& residuals, const FitOptions& options,
                          const FitProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::string e = options.validate(); !e.empty()) {
    throw std::invalid_argument("fit options: " + e);
  }
  if (std::string e = check_parameters(parameters, residual_count, options); !e.empty()) {
    throw std::invalid_argument(e);
  }
  if (!residuals) throw std::invalid_argument("fit: residuals: expected a function, got none");

  const std::size_t n = parameters.size();
  const Eigen::Index ni = static_cast<Eigen::Index>(n);
  Evaluator ev(parameters, residual_count, residuals, options);
  FitSummary out;
  out.residuals = residual_count;

  // The start batch: the given start, then the Latin-hypercube points.
  std::vector<Eigen::VectorXd> start_u;
  {
    std::vector<double> x0(n);
    for (std::size_t j = 0; j < n; ++j) x0[j] = parameters[j].start;
    start_u.push_back(ev.to_u(x0));
    if (options.starts > 1) {
      std::vector<double> lo(n), hi(n);
      for (std::size_t j = 0; j < n; ++j) {
        lo[j] = parameters[j].lower;
        hi[j] = parameters[j].upper;
      }
      for (const std::vector<double>& x :
           latin_hypercube(static_cast<std::size_t>(options.starts - 1), lo, hi, options.seed)) {
        start_u.push_back(ev.to_u(x));
      }
    }
  }
  std::vector<Evaluated> start_values = ev.evaluate(start_u);
  out.starts.resize(start_u.size());
  for (std::size_t k = 0; k < start_u.size(); ++k) {
    StartResult& s = out.starts[k];
    s.start = ev.to_x(start_u[k]);
    s.estimate = s.start;
    s.initial_cost = s.final_cost = start_values[k].cost;
    s.termination = start_values[k].finite ? "not refined" : "failed: a residual is not finite";
  }
  out.initial_cost = start_values[0].cost;

  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < start_u.size(); ++k) {
    if (start_values[k].finite) order.push_back(k);
  }
  if (order.empty()) {
    throw std::runtime_error(fmt::format(
        "fit: residuals at {} start point(s): expected finite values, got a non-finite residual "
        "at every one",
        start_u.size()));
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return start_values[a].cost < start_values[b].cost;
  });
  if (progress) {
    progress(FitProgress{static_cast<int>(order[0]), "starts", 0, start_values[order[0]].cost,
                         ev.evaluations()});
  }
  order.resize(std::min(order.size(), static_cast<std::size_t>(options.refine)));

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.num_threads = 1;  // the batch function is where the parallelism is
  if (std::string why; !solver.IsValid(&why)) {
    throw std::logic_error("fit: Ceres options not valid: " + why);  // validate() should catch it
  }

  // Without this Ceres runs a projected line search on every trial step of a
  // bounded problem, each needing a Jacobian (n more points) even for a step it
  // rejects; the active set below handles the bounds instead.
  solver.max_num_line_search_step_size_iterations = 0;
  if (std::string why; !solver.IsValid(&why)) {
    throw std::logic_error("fit: Ceres options not valid: " + why);  // validate() should catch it
  }

  std::vector<std::unique_ptr<Refinement>> refinements;
  for (std::size_t k : order) {
    auto r = std::make_unique<Refinement>();
    r->start_index = static_cast<int>(k);
    StartResult& s = out.starts[k];
    Vertex from{start_u[k], start_values[k]};
    if (options.derivative_free_iterations > 0) {
      from = nelder_mead(ev, std::move(from), options.derivative_free_iterations, options, progress,
                         r->start_index, s.derivative_free_iterations);
    }
    r->cost = std::make_unique<BatchCost>(ev, options.difference);
    r->cost->prime(from.u, from.value);
    r->u.assign(from.u.data(), from.u.data() + ni);
    refine_with_active_set(*r, ev, solver, progress);

    s.refined = true;
    s.estimate = ev.to_x(Eigen::Map<const Eigen::VectorXd>(r->u.data(), ni));
    s.final_cost = r->summary.final_cost;
    s.iterations = r->iterations;
    s.termination = fmt::format(
        "{}: {}", ceres::TerminationTypeToString(r->summary.termination_type), r->summary.message);
    if (r->passes > 1) {
      std::string names;
      for (int j : r->held)
        names += (names.empty() ? "" : ", ") + parameters[static_cast<std::size_t>(j)].name;
      s.termination += fmt::format(" (run {} of the active set; held at a bound: {})", r->passes,
                                   names.empty() ? "none" : names);
    }
    refinements.push_back(std::move(r));
  }

  // The winner: the lowest final cost among usable runs (else among all).
  Refinement* best = nullptr;
  for (const auto& r : refinements) {
    const bool usable = r->summary.IsSolutionUsable();
    if (best == nullptr || (usable && !best->summary.IsSolutionUsable()) ||
        (usable == best->summary.IsSolutionUsable() &&
         r->summary.final_cost < best->summary.final_cost)) {
      best = r.get();
    }
  }
  const StartResult& chosen = out.starts[static_cast<std::size_t>(best->start_index)];
  out.chosen_start = best->start_index;
  out.usable = best->summary.IsSolutionUsable();
  out.final_cost = best->summary.final_cost;
  out.iterations = chosen.iterations;
  out.termination = chosen.termination;
  out.jacobian_evaluations = best->jacobian_evaluations;
  out.residual_evaluations = best->residual_evaluations;
  out.ceres_brief = best->summary.BriefReport();
  out.ceres_full = best->summary.FullReport();

  const Eigen::VectorXd u_best = Eigen::Map<const Eigen::VectorXd>(best->u.data(), ni);
  const double dof = static_cast<double>(residual_count) - static_cast<double>(n);
  out.residual_variance = dof > 0 ? 2.0 * out.final_cost / dof : kNaN;

  // Covariance: Ceres' (J~^T J~)^-1 in u, J~ the transformed residuals'
  // Jacobian (of all parameters, none held), to parameter units (x = scale u)
  // and scaled by s^2.
  out.covariance = Eigen::MatrixXd::Constant(ni, ni, kNaN);
  out.correlation = Eigen::MatrixXd::Constant(ni, ni, kNaN);
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd gradient;
  const bool have_jacobian = best->cost->linearise(u_best, jacobian, gradient);
  // sigma_min / sigma_max of the Jacobian in scaled units (0 when it is zero).
  const double conditioning = [&] {
    if (!have_jacobian) return 0.0;
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(jacobian).singularValues();
    return sv[0] > 0 ? sv[sv.size() - 1] / sv[0] : 0.0;
  }();
  if (!(dof > 0)) {
    out.covariance_message = fmt::format(
        "not computable: {} residuals for {} parameters leave no degree of freedom for s^2",
        residual_count, n);
  } else if (!have_jacobian) {
    out.covariance_message = "not computable: a residual is not finite near the optimum";
  } else if (conditioning < 1e-7) {
    // Ceres' own test for DENSE_SVD (below), made here first so that Ceres does
    // not log its refusal to stderr.
    out.covariance_message = fmt::format(
        "not computable: the Jacobian is rank deficient, sigma_min / sigma_max = {:.3g} in "
        "scaled units (Ceres Covariance DENSE_SVD needs >= sqrt(min_reciprocal_condition_number) "
        "= 1e-7); see the non-identifiable combinations",
        conditioning);
  } else {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.min_reciprocal_condition_number = 1e-14;  // Ceres' default: sigma_min/sigma_max >= 1e-7
    co.null_space_rank = 0;  // fail rather than drop a null space: report it instead
    ceres::Covariance covariance(co);
    std::vector<double> block(best->u);  // the optimum (its Jacobian is cached)
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(best->cost.get(), nullptr, block.data());
    bool ok = covariance.Compute(std::vector<const double*>{block.data()}, &problem);
    if (best->cost->error()) std::rethrow_exception(best->cost->error());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cu(ni, ni);
    if (ok) ok = covariance.GetCovarianceBlock(block.data(), block.data(), cu.data());
    if (ok) {
      Eigen::VectorXd scale(ni);
      for (std::size_t j = 0; j < n; ++j) scale[static_cast<Eigen::Index>(j)] = parameters[j].scale;
      out.covariance = out.residual_variance * scale.asDiagonal() * cu * scale.asDiagonal();
      // From the unscaled covariance: the same correlation, and defined when
      // s^2 = 0 (a zero-residual fit).
      const Eigen::VectorXd sd = cu.diagonal().cwiseSqrt();
      out.correlation = cu.cwiseQuotient(sd * sd.transpose());
      out.covariance_ok = true;
    } else {
      out.covariance_message = fmt::format(
          "Ceres Covariance (DENSE_SVD) failed: the Jacobian is rank deficient, sigma_min / "
          "sigma_max = {:.3g} in scaled units (expected >= sqrt(min_reciprocal_condition_number) "
          "= 1e-7)",
          conditioning);
    }
  }

  // Identifiability: SVD of the column-normalised Jacobian.
  if (have_jacobian) {
    Eigen::MatrixXd normalised = jacobian;
    for (Eigen::Index j = 0; j < ni; ++j) {
      const double norm = normalised.col(j).norm();
      if (norm > 0) normalised.col(j) /= norm;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(normalised, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    // A thin Jacobian (fewer residuals than parameters) has n - m zero
    // singular values that JacobiSVD does not list.
    const Eigen::Index listed = sv.size();
    for (Eigen::Index k = 0; k < ni; ++k) {
      const double ratio = k < listed && sv[0] > 0 ? sv[k] / sv[0] : 0.0;
      if (ratio >= options.identifiability_threshold) continue;
      Eigen::VectorXd v = svd.matrixV().col(k);
      Eigen::Index largest = 0;
      v.cwiseAbs().maxCoeff(&largest);
      if (v[largest] < 0) v = -v;
      NonIdentifiable item;
      item.singular_value_ratio = ratio;
      item.combination.assign(v.data(), v.data() + ni);
      item.text = format_combination(parameters, v, ratio);
      out.non_identifiable.push_back(std::move(item));
    }
  }

  for (std::size_t j = 0; j < n; ++j) {
    const FitParameter& p = parameters[j];
    ParameterEstimate e;
    e.name = p.name;
    e.start = p.start;
    e.estimate = chosen.estimate[j];
    e.standard_error =
        std::sqrt(out.covariance(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)));
    e.lower = p.lower;
    e.upper = p.upper;
    e.at_lower = e.estimate - p.lower <= kAtBoundTolerance * p.scale;
    e.at_upper = p.upper - e.estimate <= kAtBoundTolerance * p.scale;
    out.parameters.push_back(std::move(e));
  }
  out.evaluations = ev.evaluations();
  out.batches = ev.batches();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string FitSummary::brief() const {
  std::size_t at_bound = 0;
  for (const ParameterEstimate& p : parameters) at_bound += (p.at_lower || p.at_upper) ? 1 : 0;
  std::string s = fmt::format(
      "fit {}: cost {:.6g} -> {:.6g} (s^2 {:.4g}), {} iterations, {} evaluations in {} batches, "
      "start {} of {}",
      usable ? "usable" : "NOT usable", initial_cost, final_cost, residual_variance, iterations,
      evaluations, batches, chosen_start, starts.size());
  if (at_bound > 0) s += fmt::format(", {} at a bound", at_bound);
  if (!non_identifiable.empty()) s += fmt::format(", {} non-identifiable", non_identifiable.size());
  if (!covariance_ok) s += ", no covariance";
  return s + "; " + termination.substr(0, termination.find(':'));
}

std::string FitSummary::full() const {
  std::string s = brief() + "\n";
  s += fmt::format("termination: {}\n", termination);
  std::size_t width = 9;
  for (const ParameterEstimate& p : parameters) width = std::max(width, p.name.size());
  s += fmt::format("{:<{}}  {:>12}  {:>12}  {:>12}  {:>12}  {:>12}\n", "parameter", width, "start",
                   "estimate", "std error", "lower", "upper");
  for (const ParameterEstimate& p : parameters) {
    s += fmt::format("{:<{}}  {:>12.6g}  {:>12.6g}  {:>12.4g}  {:>12.6g}  {:>12.6g}{}\n", p.name,
                     width, p.start, p.estimate, p.standard_error, p.lower, p.upper,
                     p.at_lower ? "  AT LOWER BOUND" : (p.at_upper ? "  AT UPPER BOUND" : ""));
  }
  if (covariance_ok) {
    s += "correlation:\n";
    for (Eigen::Index i = 0; i < correlation.rows(); ++i) {
      s += fmt::format("{:<{}}", parameters[static_cast<std::size_t>(i)].name, width);
      for (Eigen::Index j = 0; j < correlation.cols(); ++j) {
        s += fmt::format("  {:>7.3f}", correlation(i, j));
      }
      s += "\n";
    }
  } else {
    s += fmt::format("warning: no covariance: {}\n", covariance_message);
  }
  for (const ParameterEstimate& p : parameters) {
    if (p.at_lower || p.at_upper) {
      s += fmt::format(
          "warning: {} is at its {} bound: the data want it beyond; its standard error is that of "
          "the unconstrained problem\n",
          p.name, p.at_lower ? "lower" : "upper");
    }
  }
  for (const NonIdentifiable& v : non_identifiable) {
    s += fmt::format("warning: not identifiable from these data: {}\n", v.text);
  }
  s += "starts:\n";
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const StartResult& r = starts[k];
    s += fmt::format("  {:>3}{} cost {:.6g} -> {:.6g}, {} iterations{}: {}\n", k,
                     static_cast<int>(k) == chosen_start ? "*" : " ", r.initial_cost, r.final_cost,
                     r.iterations,
                     r.derivative_free_iterations > 0
                         ? fmt::format(" (+{} Nelder-Mead)", r.derivative_free_iterations)
                         : std::string(),
                     r.termination);
  }
  return s;
}

}  // namespace railval::validation
