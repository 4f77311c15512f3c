/// @file sim/sensitivity.hpp
/// Differentiated dynamic runs: the forward sensitivities s_j = dy/dp_j of the state y = [q, qd] with respect to
/// named parameters (controller gains, task parameters, the arm's L, Lc, m, I, B, m_load, g0, the initial state),
/// integrated by CVODES beside the state (staggered corrector, in the error test), and the exact Jacobian df/dy for
/// the Newton iteration of BDF runs. Both come from one forward-mode AutoDiff pass through the same model,
/// controller and task the plain run uses, on Dual: seeding y with the directions s_j and the parameters with unit
/// vectors gives sdot_j = f_y s_j + df/dp_j exactly (the sensitivity equations, Hindmarsh et al., CVODES guide
/// eq. 5.1), with no difference quotient anywhere.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <nrplanar/aba.hpp>

#include "blueprint.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// What to differentiate a dynamic run by, and how.
struct Differentiation {
  /// The parameters (resolve_parameters): fields of the controller and the task, "L", "Lc", "m", "I", "B",
  /// "m_load", "g0" (a per-link name means all its links) and "q0", "qd0". Result::sensitivity holds them in
  /// this order.
  std::vector<std::string> parameters;
  /// Newton's Jacobian df/dy from AutoDiff instead of CVODE's difference quotients (runs with Newton iteration).
  bool exact_jacobian = false;
};

namespace detail {

/// The closed-loop right-hand side f(t, y) on Dual for direction + size directions: the plant's arm, the
/// controller and the task lifted with the parameters first .. first + size - 1 of `ps` seeded along the directions
/// direction .. direction + size - 1 (none for an empty list), and y seeded by the caller (along all of them).
class DualLoop {
 public:
  DualLoop(const Modeld& model, const ControllerBlueprint& c, const TaskBlueprint& t, const std::vector<Parameter>& ps,
           int first, int size, int direction = 0)
      : size_(direction + size), n_(model.n()),
        model_(lift_model(model, seeding_of(ps, Parameter::model, first, size, direction))), data_(model_),
        controller_(c.make_dual(seeding_of(ps, Parameter::controller, first, size, direction))),
        q_(n_), qd_(n_), tau_(n_) {
    if (!t.empty()) task_ = t.make_dual(seeding_of(ps, Parameter::task, first, size, direction));
  }

  /// Evaluates f at (t, y) with y_i's derivative k = dir(i, k); then derivative(i, k) = (df/dy dir_k + df/dp_k)_i.
  template <typename Dir>
  void evaluate(double t, const double* y, Dir&& dir) {
    const Dual time(t, Derivatives::Zero());
    for (long i = 0; i < n_; ++i) {
      q_(i) = Dual(y[i], Derivatives::Zero());
      qd_(i) = Dual(y[n_ + i], Derivatives::Zero());
      for (int k = 0; k < size_; ++k) {
        q_(i).derivatives()(k) = dir(i, k);
        qd_(i).derivatives()(k) = dir(n_ + i, k);
      }
    }
    if (task_) task_(time, ref_);
    controller_(time, q_, qd_, ref_, tau_);
    qdd_ = &aba(model_, data_, q_, qd_, tau_);
  }
  /// Derivative k of component i of f = [qd, qdd] at the last evaluation.
  double derivative(long i, int k) const {
    return i < n_ ? qd_(i).derivatives()(k) : (*qdd_)(i - n_).derivatives()(k);
  }
  /// Derivative k of the controller's torque tau_i at the last evaluation.
  double tau_derivative(long i, int k) const { return tau_(i).derivatives()(k); }
  /// The joint angles, velocities and commanded torques of the last evaluation, with their derivatives.
  const DualVector& q() const { return q_; }
  const DualVector& qd() const { return qd_; }    ///< see q()
  const DualVector& tau() const { return tau_; }  ///< see q()
  /// The task error x_ref - x of the tip at the last evaluation, with its derivatives (computed on demand): the
  /// tip x = sum_i L_i (cos phi_i, sin phi_i), phi_i = q_1 + ... + q_i (eq. 1), alone, not fast_kinematics' J.
  const DualReference::Vector2& error() {
    e_ = ref_.x;
    Dual phi(0.0, Derivatives::Zero());
    for (long i = 0; i < n_; ++i) {
      phi += q_(i);
      const double c = std::cos(phi.value()), s = std::sin(phi.value());
      const Dual cphi(c, -s * phi.derivatives()), sphi(s, c * phi.derivatives());
      e_(0) -= model_.L()(i) * cphi;
      e_(1) -= model_.L()(i) * sphi;
    }
    return e_;
  }

 private:
  int size_;
  long n_;
  DualModel model_;
  Data<Dual> data_;
  DualController controller_;
  DualTask task_;
  DualVector q_, qd_, tau_;
  DualReference ref_;
  DualReference::Vector2 e_;
  const DualVector* qdd_ = nullptr;
};

/// The dynamic closed loop with its derivatives: CVODES's sensitivity right-hand side and Newton's Jacobian from
/// DualLoops, kMaxDirections directions per pass.
class DifferentiatedLoop final : public DynamicLoop {
 public:
  DifferentiatedLoop(const Modeld& model, const ControllerFunction& c, const TaskFunction& task, const Plant& plant,
                     const Options& o, const ControllerBlueprint& cb, const TaskBlueprint& tb,
                     std::vector<Parameter> ps, bool exact_jacobian)
      : DynamicLoop(model, c, task, plant, o), ps_(std::move(ps)), count_(static_cast<int>(parameter_count(ps_))) {
    for (int first = 0; first < count_; first += kMaxDirections)
      sens_.push_back({first, std::make_unique<DualLoop>(model, cb, tb, ps_, first,
                                                         std::min(kMaxDirections, count_ - first))});
    const int d = static_cast<int>(dim());
    if (exact_jacobian)
      for (int first = 0; first < d; first += kMaxDirections)
        jac_.push_back({first, std::make_unique<DualLoop>(model, cb, tb, std::vector<Parameter>{}, first,
                                                          std::min(kMaxDirections, d - first))});
  }

  int sensitivity_count() const override { return count_; }
  void sensitivity_scales(double* pbar) const override {
    for (const auto& p : ps_)
      for (long e = 0; e < p.size; ++e) pbar[p.offset + e] = p.scale;
  }
  /// s_j(t0) = d y0 / d p_j: unit vectors for the entries of q0 and qd0, zero for the rest.
  void sensitivity_initial(double* const* s0) const override {
    for (int j = 0; j < count_; ++j) std::fill_n(s0[j], dim(), 0.0);
    for (const auto& p : ps_)
      if (p.group == Parameter::initial)
        for (long e = 0; e < p.size; ++e) s0[p.offset + e][(p.name == "qd0" ? n_ : 0) + e] = 1.0;
  }
  void sensitivity_rhs(double t, const double* y, const double* const* s, double* const* sdot) override {
    for (auto& [first, loop] : sens_) {
      const int f = first;
      loop->evaluate(t, y, [&](long i, int k) { return s[f + k][i]; });
      for (int k = 0; k < kMaxDirections && f + k < count_; ++k)
        for (long i = 0; i < dim(); ++i) sdot[f + k][i] = loop->derivative(i, k);
    }
  }
  long tau_sensitivity_columns() const override { return options_.record_torques ? n_ * count_ : 0; }
  long error_sensitivity_columns() const override { return task_ ? 2 * count_ : 0; }
  /// At an output sample: d tau / dp_j = tau_y s_j + dtau/dp_j from the sensitivities' Dual pass, read at tau, and
  /// d error / dp_j = d x_ref / dp_j - J(q) (dq / dp_j) - dx/dp_j (the tip moves with the lengths L itself), from
  /// the tip's kinematics on the same pass.
  void record_sensitivity(double t, const double* y, const double* s, Result& r, long row) override {
    const long d = dim();
    for (auto& [first, loop] : sens_) {
      const int f = first;
      loop->evaluate(t, y, [&](long i, int k) { return s[d * (f + k) + i]; });
      const DualReference::Vector2* e = task_ ? &loop->error() : nullptr;  // once for all the pass's directions
      for (int k = 0; k < kMaxDirections && f + k < count_; ++k) {
        if (options_.record_torques)
          for (long i = 0; i < n_; ++i) r.tau_sensitivity(row, n_ * (f + k) + i) = loop->tau_derivative(i, k);
        if (e)
          for (long i = 0; i < 2; ++i) r.error_sensitivity(row, 2 * (f + k) + i) = (*e)(i).derivatives()(k);
      }
    }
  }
  bool has_jacobian() const override { return !jac_.empty(); }
  /// J = df/dy, column-major dim x dim: column c is f's derivative along the unit direction e_c.
  void jacobian(double t, const double* y, double* J) override {
    const long d = dim();
    for (auto& [first, loop] : jac_) {
      const int f = first;
      loop->evaluate(t, y, [&](long i, int k) { return i == f + k ? 1.0 : 0.0; });
      for (int k = 0; k < kMaxDirections && f + k < d; ++k)
        for (long i = 0; i < d; ++i) J[(f + k) * d + i] = loop->derivative(i, k);
    }
  }

 private:
  struct Chunk {
    int first;
    std::unique_ptr<DualLoop> loop;
  };
  std::vector<Parameter> ps_;
  int count_;
  std::vector<Chunk> sens_, jac_;
};

/// The checks of a differentiated run (`what`: the route, for the messages) and its flat parameter list, the
/// initial state's scales set from q0 and qd0: sizes, names, and a plant and controller without switching.
inline std::vector<Parameter> differentiable_run(const std::string& what, const std::vector<std::string>& names,
                                                 const Modeld& model, const ControllerBlueprint& controller,
                                                 const TaskBlueprint& task, const VectorXd& q0, const VectorXd& qd0,
                                                 const Options& options, const Plant& plant) {
  check_vector("q0", q0, model.n());
  check_vector("qd0", qd0, model.n());
  std::vector<Parameter> ps = resolve_parameters(names, model, controller, task);
  for (auto& p : ps)  // the initial state's scales: known only here
    if (p.group == Parameter::initial) p.scale = field_scale(p.name == "q0" ? q0 : qd0);
  if (plant.limits.saturates() || plant.limits.stops())
    fail("limits", what + " need a plant without torque limits or joint stops (their switching is not "
                          "differentiated yet)");
  if (plant.contact)
    fail("contact", what + " need a plant without contact (its state and its switching are not differentiated yet)");
  if (options.control_period > 0)
    fail("control_period", what + " need a continuous controller (control_period = 0), got " +
                               num(options.control_period));
  return ps;
}

}  // namespace detail

/// \brief A dynamic closed-loop run (as simulate) with its derivatives: Result::sensitivity holds d[q, qd](t)/dp
/// for the parameters `d.parameters` at every output time (layout there), and with d.exact_jacobian the Newton
/// iteration uses the exact df/dy. The arm's parameters are the plant's (`model`): the controller keeps the
/// model it was built on.
/// \param controller, task the blueprints (controller_blueprint, task_blueprint; task may be empty)
/// \param q0 [rad], qd0 [rad/s] initial state (dim n)
/// \throws ParameterError for an unknown, repeated or empty parameter name (listing the run's parameters), and
///         for a plant with torque limits or joint stops or a sampled controller (their switching is not
///         differentiated yet); otherwise as simulate.
inline Result simulate_differentiated(const Modeld& model, const ControllerBlueprint& controller,
                                      const TaskBlueprint& task, const VectorXd& q0, const VectorXd& qd0,
                                      const Differentiation& d, const Options& options = {},
                                      const Plant& plant = {}) {
  const long n = model.n();
  std::vector<Parameter> ps =
      detail::differentiable_run("sensitivities and the exact Jacobian", d.parameters, model, controller, task, q0,
                                 qd0, options, plant);
  const ControllerFunction c = controller.make();
  const TaskFunction t = task.empty() ? TaskFunction() : task.make();
  std::vector<std::pair<std::string, long>> names;
  for (const auto& p : ps) names.emplace_back(p.name, p.size);
  detail::DifferentiatedLoop sys(model, c, t, plant, options, controller, task, std::move(ps), d.exact_jacobian);
  VectorXd y(2 * n);
  y << q0, qd0;
  Result r = detail::run(sys, y, options);
  r.sensitivity_parameters = std::move(names);
  return r;
}

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
