/// @file sim/adjoint.hpp
/// Adjoint gradients of a run's cost G = int_t0^T l(t, y, p) dt + phi(y(T), p) by many parameters at once: one
/// forward run that keeps CVODES's checkpoints (y interpolated by the forward steps' polynomials), then one backward
/// integration of the adjoint lambda' = -f_y^T lambda - l_y^T from lambda(T) = phi_y^T, with the quadrature
/// dG/dp = phi_p + int_t0^T (l_p + lambda^T f_p) dt + lambda(t0)^T dy0/dp (Cao, Li, Petzold and Serban, SIAM J.
/// Sci. Comput. 24, 2003; CVODES guide, adjoint sensitivity analysis). f_y, f_p, l_y and l_p come from the same
/// passes as the forward sensitivities (sim/sensitivity.hpp): (2n + p) / 8 of them at each backward time, shared by
/// the right-hand side, the Newton matrix and the quadrature there; those that carry only the arm's parameters run
/// the inverse dynamics on Dual alone, not the controller and the task.
#pragma once

#include <nrplanar/abi.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cost.hpp"
#include "sensitivity.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// A run's cost with its gradient (adjoint_gradient).
struct AdjointGradient {
  Result run;          ///< the forward run, as simulate gives it
  double value = 0.0;  ///< G, the weighted sum of the terms below
  // the terms' values, unweighted; a term of weight 0 is integrated without error control of its own
  double tracking = 0.0;  ///< int |x_ref - x|^2 dt [m^2 s] (unweighted)
  double effort = 0.0;    ///< int |tau|^2 dt [N^2 m^2 s] (unweighted)
  double energy = 0.0;    ///< int sum_i |tau_i qd_i| dt [J] (unweighted)
  double criterion = 0.0; ///< int w(q) dt of the cost's criterion [s [w]] (unweighted; 0 without one)
  double terminal = 0.0;  ///< |x_ref - x|^2 at t_end [m^2] (unweighted)
  double integral = 0.0;  ///< int l dt of the user's integrand (0 without one)
  /// dG/dp, the parameters' entries one after the other in the order of `parameters`.
  VectorXd gradient;
  std::vector<std::pair<std::string, long>> parameters;  ///< the parameters' names and sizes
  Stats backward;  ///< the backward integration's counters (each new backward time runs the AutoDiff passes)
};

namespace detail {

/// The dynamic closed loop of a forward run with checkpoints and its adjoint system: f_y, l_y, f_p and l_p at a
/// backward time from DualLoops seeded along the unit directions of y and the parameters, 8 directions a pass.
class AdjointLoop final : public DynamicLoop {
 public:
  /// The checkpoint interval: every this many forward steps (each keeps its interpolation data), more than a run
  /// such as example 1 takes, so that the backward run needs no forward recomputation.
  static constexpr int kCheckpointSteps = 2000;
  /// Quadratures after the gradient's: tracking, effort, energy, criterion, the user's integral.
  static constexpr int kTerms = 5;

  AdjointLoop(const Modeld& model, const ControllerFunction& c, const TaskFunction& task, const Plant& plant,
              const Options& o, const ControllerBlueprint& cb, const TaskBlueprint& tb, std::vector<Parameter> ps,
              const Cost& cost)
      : DynamicLoop(model, c, task, plant, o), ps_(std::move(ps)), count_(static_cast<int>(parameter_count(ps_))),
        cost_(cost), Fy_(MatrixXd::Zero(dim(), dim())), ly_(VectorXd::Zero(dim())),
        Fp_(MatrixXd::Zero(dim(), count_)), lp_(VectorXd::Zero(count_)) {
    // The passes' parameters: the controller's and the task's first, then the arm's, whose passes need neither the
    // controller nor the task once y's are done (DualLoop::evaluate_parameters); not the initial state's, on which
    // f and l do not depend (their f_p and l_p stay 0). column_[k]: the gradient entry of the passes' parameter k.
    std::vector<Parameter> passes;
    for (const bool arm : {false, true})
      for (const auto& p : ps_)
        if (p.group != Parameter::initial && (p.group == Parameter::model) == arm) {
          passes.push_back(p);
          passes.back().offset = static_cast<long>(column_.size());
          for (long e = 0; e < p.size; ++e) column_.push_back(static_cast<int>(p.offset + e));
        }
    // The directions: y's 2n unit vectors, then those parameters, kMaxDirections a pass. Both are needed at every
    // backward time (the right-hand side and the Newton matrix there, the quadrature once the step is done), so a
    // pass may carry some of each.
    const auto point = std::make_shared<PlantPoint>(model);
    const int d = static_cast<int>(dim()), np = static_cast<int>(column_.size()), total = d + np;
    for (int g = 0; g < total; g += kMaxDirections) {
      const int ky = std::clamp(d - g, 0, kMaxDirections), pfirst = std::max(0, g - d);
      const int psize = std::min(kMaxDirections - ky, np - pfirst);
      auto loop = std::make_unique<DualLoop>(model, cb, tb, passes, point, pfirst, psize, ky);
      DualCriterion w = cost.w.empty() ? DualCriterion() : cost.w.make_dual(loop->model());  // on the pass's arm
      chunks_.push_back({g, ky, pfirst, std::move(loop), std::move(w)});
    }
    partials_.q = partials_.qd = partials_.tau = VectorXd::Zero(n_);
    q_value_ = qd_value_ = tau_value_ = VectorXd::Zero(n_);
  }

  int adjoint_steps() const override { return kCheckpointSteps; }
  long adjoint_quadratures() const override { return count_ + kTerms; }

  /// lambda' = -f_y^T lambda - l_y^T.
  void adjoint_rhs(double t, const double* y, const double* lambda, double* rate) override {
    at(t, y);
    const Eigen::Map<const VectorXd> l(lambda, dim());
    Eigen::Map<VectorXd> r(rate, dim());
    r = -ly_;
    r.noalias() -= Fy_.transpose() * l;  // in place: a product inside a sum would be a heap temporary
  }
  /// The gradient's rates -(l_p + f_p^T lambda), then the terms' -l: integrated from 0 at T back to t0, they give
  /// the integrals from t0 to T.
  void adjoint_quadrature(double t, const double* y, const double* lambda, double* rate) override {
    at(t, y);
    const Eigen::Map<const VectorXd> l(lambda, dim());
    Eigen::Map<VectorXd> r(rate, count_);
    r = -lp_;
    r.noalias() -= Fp_.transpose() * l;
    for (int k = 0; k < kTerms; ++k) rate[count_ + k] = -terms_[k];
  }
  /// d lambda' / d lambda = -f_y^T, column-major.
  void adjoint_jacobian(double t, const double* y, double* JB) override {
    at(t, y);
    Eigen::Map<MatrixXd>(JB, dim(), dim()) = -Fy_.transpose();
  }

  /// At T: lambda(T) = phi_y^T and phi_p, phi = terminal |e(T)|^2 (the error's reference depends on the task's
  /// parameters, its tip on q and L); returns |e(T)|^2.
  double terminal(double T, const double* y, VectorXd& lambda, VectorXd& phi_p) {
    lambda.setZero(dim());
    phi_p.setZero(count_);
    if (!(cost_.terminal > 0)) return 0.0;
    double value = 0.0;
    for (auto& c : chunks_) {
      evaluate(c, T, y);
      const auto& e = c.loop->error();
      const Dual phi = cost_.terminal * e.squaredNorm();
      for (int k = 0; k < c.ky; ++k) lambda(c.first + k) = phi.derivatives()(k);
      for (int k = c.ky; k < kMaxDirections && c.pfirst + k - c.ky < passes(); ++k)
        phi_p(column_[c.pfirst + k - c.ky]) = phi.derivatives()(k);
      value = e.squaredNorm().value();
    }
    return value;
  }

  const std::vector<Parameter>& parameters() const { return ps_; }
  int count() const { return count_; }

 private:
  /// One pass: the directions first .. first + kMaxDirections - 1 of [y, p]; ky of them y's, then the passes'
  /// parameters from pfirst.
  struct Chunk {
    int first, ky, pfirst;
    std::unique_ptr<DualLoop> loop;
    DualCriterion w;  // the cost's criterion on the pass's arm (empty without one)
  };
  using Terms = std::array<double, kTerms>;

  void evaluate(Chunk& c, double t, const double* y) {
    const int first = c.first, ky = c.ky;
    if (ky == 0) return c.loop->evaluate_parameters(t, y);
    c.loop->evaluate(t, y, [&](long i, int k) { return k < ky && i == first + k ? 1.0 : 0.0; });
  }
  int passes() const { return static_cast<int>(column_.size()); }  ///< the parameters the passes carry

  /// l's derivatives along the directions of `loop`'s last evaluation into dl (kMaxDirections entries), its
  /// unweighted terms' values into terms_.
  void integrand(double t, Chunk& c, double* dl) {
    DualLoop& loop = *c.loop;
    Dual l(0.0, Derivatives::Zero());
    terms_.fill(0.0);
    const bool user = static_cast<bool>(cost_.integrand);
    const DualReference::Vector2* e = cost_.tracking > 0 || user ? &loop.error() : nullptr;
    if (e) {
      const Dual tracking = e->squaredNorm();
      terms_[0] = tracking.value();
      if (cost_.tracking > 0) l += cost_.tracking * tracking;
    }
    const Dual effort = loop.tau().squaredNorm();
    terms_[1] = effort.value();
    if (cost_.effort > 0) l += cost_.effort * effort;
    Dual energy(0.0, Derivatives::Zero());
    for (long i = 0; i < n_; ++i) {  // each joint's |power|
      const Dual power = loop.tau()(i) * loop.qd()(i);
      energy += abs(power);
    }
    terms_[2] = energy.value();
    if (cost_.energy > 0) l += cost_.energy * energy;
    if (c.w) {
      const Dual w = c.w(loop.q());
      terms_[3] = w.value();
      l += cost_.criterion * w;
    }
    for (int k = 0; k < kMaxDirections; ++k) dl[k] = l.derivatives()(k);
    if (!user) return;
    for (long i = 0; i < n_; ++i) {
      q_value_(i) = loop.q()(i).value();
      qd_value_(i) = loop.qd()(i).value();
      tau_value_(i) = loop.tau()(i).value();
    }
    const Eigen::Vector2d e_value((*e)(0).value(), (*e)(1).value());
    partials_.q.setZero();
    partials_.qd.setZero();
    partials_.tau.setZero();
    partials_.e.setZero();
    terms_[4] = cost_.integrand(t, q_value_, qd_value_, tau_value_, has_task() ? e_value : Eigen::Vector2d::Zero(),
                                partials_);
    if (partials_.q.size() != n_ || partials_.qd.size() != n_ || partials_.tau.size() != n_)
      throw std::invalid_argument("cost integrand: its partial derivatives must keep their sizes (n = " +
                                  std::to_string(n_) + ")");
    for (int k = 0; k < kMaxDirections; ++k) {
      double s = 0.0;
      for (long i = 0; i < n_; ++i)
        s += partials_.q(i) * loop.q()(i).derivatives()(k) + partials_.qd(i) * loop.qd()(i).derivatives()(k) +
             partials_.tau(i) * loop.tau()(i).derivatives()(k);
      if (has_task()) s += partials_.e(0) * (*e)(0).derivatives()(k) + partials_.e(1) * (*e)(1).derivatives()(k);
      dl[k] += s;
    }
  }
  bool has_task() const { return static_cast<bool>(task_); }

  /// f_y, l_y, f_p, l_p and the terms at (t, y), unless they are there already (CVODES asks for the right-hand
  /// side, the Newton matrix and the quadrature at the same backward time and interpolated state).
  void at(double t, const double* y) {
    const Eigen::Map<const VectorXd> v(y, dim());
    if (t == t_at_ && y_at_.size() == dim() && y_at_ == v) return;
    t_at_ = t;
    y_at_ = v;
    for (auto& c : chunks_) {
      evaluate(c, t, y);
      integrand(t, c, dl_.data());
      for (int k = 0; k < c.ky; ++k) {
        for (long i = 0; i < dim(); ++i) Fy_(i, c.first + k) = c.loop->derivative(i, k);
        ly_(c.first + k) = dl_[k];
      }
      for (int k = c.ky; k < kMaxDirections && c.pfirst + k - c.ky < passes(); ++k) {
        const int j = column_[c.pfirst + k - c.ky];
        for (long i = 0; i < dim(); ++i) Fp_(i, j) = c.loop->derivative(i, k);
        lp_(j) = dl_[k];
      }
    }
  }

  std::vector<Parameter> ps_;
  int count_;
  Cost cost_;
  std::vector<int> column_;
  std::vector<Chunk> chunks_;
  MatrixXd Fy_;  // f_y at (t_at_, y_at_)
  VectorXd ly_;  // l_y there
  MatrixXd Fp_;  // f_p there
  VectorXd lp_;  // l_p there
  Terms terms_{};  // the terms' values there
  std::array<double, kMaxDirections> dl_{};
  double t_at_ = std::numeric_limits<double>::quiet_NaN();
  VectorXd y_at_;
  IntegrandPartials partials_;
  VectorXd q_value_, qd_value_, tau_value_;
};

}  // namespace detail

namespace detail {

/// The cost's terms' magnitudes estimated from a run's samples (trapezoidal rule of their absolute values; 0 where
/// the samples lack them) and the sum of their weighted magnitudes with the terminal term's (without the user's
/// integrand, which only the backward run evaluates).
struct Estimate {
  double tracking = 0, effort = 0, energy = 0, criterion = 0, value = 0;
};
inline Estimate estimate(const Result& r, const Cost& cost, double terminal) {
  Estimate e;
  if (!cost.w.empty()) {
    const auto w = cost.w.make();
    double before = std::abs(w(r.q.row(0).transpose()));
    for (long k = 1; k < r.size(); ++k) {
      const double now = std::abs(w(r.q.row(k).transpose()));
      e.criterion += (r.t(k) - r.t(k - 1)) / 2 * (before + now);
      before = now;
    }
  }
  const bool tracking = r.error.rows() == r.size() && r.error.allFinite(), effort = r.tau.cols() > 0;
  auto power = [&](long k) { return r.tau.row(k).cwiseProduct(r.qd.row(k)).cwiseAbs().sum(); };
  for (long k = 1; k < r.size(); ++k) {
    const double h = (r.t(k) - r.t(k - 1)) / 2;
    if (tracking) e.tracking += h * (r.error.row(k).squaredNorm() + r.error.row(k - 1).squaredNorm());
    if (effort) e.effort += h * (r.tau.row(k).squaredNorm() + r.tau.row(k - 1).squaredNorm());
    if (effort) e.energy += h * (power(k) + power(k - 1));
  }
  e.value = cost.tracking * e.tracking + cost.effort * e.effort + cost.energy * e.energy +
            std::abs(cost.criterion) * e.criterion + cost.terminal * terminal;
  return e;
}

}  // namespace detail

/// \brief The cost of a dynamic closed-loop run (as simulate) and its exact gradient by the parameters `wrt` from
/// one forward run with checkpoints and one backward adjoint integration, whatever their number. The cost is the
/// continuous G = tracking int |e|^2 dt + effort int |tau|^2 dt + energy int sum_i |tau_i qd_i| dt + criterion
/// int w(q) dt + int l dt + terminal |e(T)|^2, e = x_ref - x of the tip, tau the commanded torque and w the cost's
/// criterion (Cost::w), integrated to CVODE's tolerances.
/// \param wrt parameter names as Differentiation::parameters (controller and task fields, L, Lc, m, I, B, m_load,
///        g0, q0, qd0)
/// \throws ParameterError for an unknown parameter, a cost without a term, a tracking or terminal term without a
///         task, a criterion weight without a criterion, and the plants simulate_differentiated refuses;
///         SimulationError (with the forward run) when the forward or the backward integration fails, or the cost
///         is not finite.
inline AdjointGradient adjoint_gradient(const Modeld& model, const ControllerBlueprint& controller,
                                        const TaskBlueprint& task, const VectorXd& q0, const VectorXd& qd0,
                                        const std::vector<std::string>& wrt, const Cost& cost,
                                        const Options& options = {}, const Plant& plant = {}) {
  const long n = model.n();
  std::vector<Parameter> ps =
      detail::differentiable_run("the adjoint gradient and its forward run", wrt, model, controller, task, q0, qd0,
                                 options, plant);
  catalog::check(cost);
  if (!(cost.tracking > 0 || cost.effort > 0 || cost.energy > 0 || cost.criterion != 0 || cost.terminal > 0 ||
        cost.integrand))
    detail::fail("cost", "has no term: give tracking, effort, energy or terminal a positive weight, criterion a "
                         "nonzero one, or an integrand");
  if (cost.criterion != 0 && cost.w.empty())
    detail::fail("cost", "criterion has weight " + detail::str17(cost.criterion) + " and the cost no criterion w");
  if ((cost.tracking > 0 || cost.terminal > 0) && task.empty())
    detail::fail("cost", "tracking and terminal weigh the task error, and the run has no task");
  AdjointGradient out;
  for (const auto& p : ps) out.parameters.emplace_back(p.name, p.size);
  const ControllerFunction c = controller.make();
  const TaskFunction t = task.empty() ? TaskFunction() : task.make();
  detail::AdjointLoop sys(model, c, t, plant, options, controller, task, std::move(ps), cost);
  VectorXd y(2 * n);
  y << q0, qd0;
  out.run = detail::run(sys, y, options, [&](Integrator& cv, Result& r) {
    VectorXd yT(2 * n);
    cv.interpolate(options.t_end, yT);
    VectorXd lambda, phi_p;
    out.terminal = sys.terminal(options.t_end, yT.data(), lambda, phi_p);
    const int p = sys.count();
    // The error weights: lambda = dG/dy and the quadratures start at 0 at T, where the state's absolute tolerance
    // alone would hold the first backward steps to its units. They are scaled by the cost too, as CVODES scales
    // the forward sensitivities by the parameters: G estimated from the samples (or lambda(T), if larger), a
    // gradient entry by G / |p_j|, each term by its own estimate; never below the state's atol. A term the cost
    // does not weigh is reported but leaves the steps to the rest (the kinks of |tau_i qd_i| would set them): an
    // absolute tolerance no step exceeds.
    const detail::Estimate est = detail::estimate(r, cost, out.terminal);
    auto weight = [&](double magnitude) { return std::max(options.atol, options.rtol * magnitude); };
    auto term = [&](double w, double magnitude) { return w != 0 ? weight(magnitude) : 1e100; };
    VectorXd quadrature = VectorXd::Zero(sys.adjoint_quadratures()), quadrature_atol(sys.adjoint_quadratures());
    for (const auto& par : sys.parameters())
      quadrature_atol.segment(par.offset, par.size).setConstant(weight(est.value / par.scale));
    quadrature_atol.tail(detail::AdjointLoop::kTerms) << term(cost.tracking, est.tracking),
        term(cost.effort, est.effort), term(cost.energy, est.energy), term(cost.criterion, est.criterion),
        options.atol;
    out.backward = cv.backward(options.t_end, options.t0, lambda, quadrature, options.rtol,
                               weight(std::max(est.value, lambda.cwiseAbs().maxCoeff())), quadrature_atol,
                               options.max_steps);
    out.gradient = quadrature.head(p) + phi_p;
    for (const auto& par : sys.parameters())
      if (par.group == Parameter::initial)
        for (long e = 0; e < par.size; ++e) out.gradient(par.offset + e) += lambda((par.name == "qd0" ? n : 0) + e);
    out.tracking = quadrature(p);
    out.effort = quadrature(p + 1);
    out.energy = quadrature(p + 2);
    out.criterion = quadrature(p + 3);
    out.integral = quadrature(p + 4);
    out.value = cost.tracking * out.tracking + cost.effort * out.effort + cost.energy * out.energy +
                cost.criterion * out.criterion + out.integral + cost.terminal * out.terminal;
    if (!std::isfinite(out.value) || !out.gradient.allFinite())
      throw std::runtime_error("the cost or its gradient is not finite (cost " + detail::str17(out.value) + ")");
  });
  return out;
}

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
