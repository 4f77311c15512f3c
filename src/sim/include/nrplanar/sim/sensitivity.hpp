/// @file sim/sensitivity.hpp
/// Differentiated dynamic runs: the forward sensitivities s_j = dy/dp_j of the state y = [q, qd] with respect to
/// named parameters (controller gains, task parameters, the arm's L, Lc, m, I, B, m_load, g0, the initial state),
/// integrated by CVODES with the state as one augmented state (in the error test, sim/integrator.hpp), and the
/// exact Jacobian df/dy for the Newton iteration of BDF runs. Both come from forward-mode AutoDiff through the same
/// controller and task the plain run uses, on Dual, and from the plant's analytic derivatives (aba_derivatives, with
/// the inverse dynamics on Dual for the arm's own parameters): seeding y with the directions s_j and the parameters
/// with unit vectors gives sdot_j = f_y s_j + df/dp_j exactly (the sensitivity equations, Hindmarsh et al., CVODES
/// guide eq. 5.1), with no difference quotient anywhere.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nrplanar/derivatives.hpp>
#include <nrplanar/rnea.hpp>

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
  /// Newton's Jacobian df/dy from AutoDiff instead of CVODE's difference quotients (runs with Newton iteration;
  /// always, with parameters: the Newton matrix of the state and its sensitivities is made of it).
  bool exact_jacobian = false;
};

namespace detail {

/// The plant's forward dynamics at one (t, y) with their analytic partial derivatives (aba_derivatives: qdd,
/// d qdd / dq, d qdd / dqd, H^-1), shared by the passes of one loop there: every pass needs them, and they cost
/// less once on double (O(n^2)) than the articulated-body algorithm on Dual in each pass. Also the torque and the
/// reference's tip they were taken at, for the passes that seed only the arm's parameters.
class PlantPoint {
 public:
  explicit PlantPoint(const Modeld& model)
      : model_(model), data_(model_), W_(model.n(), 3 * model.n()), tau_(model.n()),
        y_(VectorXd::Constant(2 * model.n(), std::numeric_limits<double>::quiet_NaN())) {}

  /// True when the point holds (t, y) (a NaN never matches: such a point is recomputed).
  bool at(double t, const double* y) const {
    return t == t_ && Eigen::Map<const VectorXd>(y, y_.size()) == y_;
  }
  /// Takes the plant's dynamics at (t, y) under the torque tau, with the reference's tip x_ref.
  void update(double t, const double* y, const VectorXd& tau, const Eigen::Vector2d& x_ref) {
    const long n = model_.n();
    y_ = Eigen::Map<const VectorXd>(y, 2 * n);
    tau_ = tau;
    x_ref_ = x_ref;
    t_ = t;
    aba_derivatives(model_, data_, y_.head(n), y_.tail(n), tau_);
    W_ << data_.dqdd_dq, data_.dqdd_dqd, data_.Minv;
  }
  const VectorXd& qdd() const { return data_.qdd; }  ///< the accelerations [rad/s^2] at the point
  /// [d qdd / dq, d qdd / dqd, H^-1] at the point (n x 3n, rows contiguous: each derivative is a row times a
  /// column of directions).
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& W() const { return W_; }
  const VectorXd& tau() const { return tau_; }             ///< the torque [N m] at the point
  const Eigen::Vector2d& x_ref() const { return x_ref_; }  ///< the reference's tip [m] at the point

 private:
  Modeld model_;
  Data<double> data_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W_;
  VectorXd tau_, y_;
  Eigen::Vector2d x_ref_ = Eigen::Vector2d::Zero();
  double t_ = std::numeric_limits<double>::quiet_NaN();
};

/// True when one of the parameters first .. first + size - 1 of the flat list `ps` belongs to `group`.
inline bool seeds(const std::vector<Parameter>& ps, Parameter::Group group, int first, int size) {
  for (const auto& p : ps)
    if (p.group == group && p.offset < first + size && p.offset + p.size > first) return true;
  return false;
}

/// The closed-loop right-hand side f(t, y) on Dual for direction + size directions: the plant's arm, the
/// controller and the task lifted with the parameters first .. first + size - 1 of `ps` seeded along the directions
/// direction .. direction + size - 1 (none for an empty list), and y seeded by the caller (along all of them).
/// The controller and the task run on Dual; the plant's accelerations follow from its analytic derivatives at the
/// shared PlantPoint, d qdd = A_q dq + A_qd dqd + H^-1 (d tau - d rnea / d theta), the last term (the arm's own
/// parameters theta at fixed q, qd, qdd, from the inverse dynamics on Dual) only in a pass that seeds them.
class DualLoop {
 public:
  DualLoop(const Modeld& model, const ControllerBlueprint& c, const TaskBlueprint& t, const std::vector<Parameter>& ps,
           std::shared_ptr<PlantPoint> point, int first, int size, int direction = 0)
      : size_(direction + size), n_(model.n()),
        model_(lift_model(model, seeding_of(ps, Parameter::model, first, size, direction))), data_(model_),
        controller_(c.make_dual(seeding_of(ps, Parameter::controller, first, size, direction))),
        point_(std::move(point)), arm_seeded_(seeds(ps, Parameter::model, first, size)),
        parameters_only_(direction == 0 && !seeds(ps, Parameter::controller, first, size) &&
                         !seeds(ps, Parameter::task, first, size)),
        q_(n_), qd_(n_), tau_(n_), qc_(n_), qdc_(n_), qddc_(n_), tau_value_(n_), D_(3 * n_, kMaxDirections),
        dqdd_(n_, kMaxDirections) {
    if (!t.empty()) task_ = t.make_dual(seeding_of(ps, Parameter::task, first, size, direction));
  }

  /// How far evaluate goes: the task (error()), the controller too (tau()), or the plant's accelerations too
  /// (derivative()).
  enum class Upto { task, controller, plant };

  /// Evaluates f at (t, y) with y_i's derivative k = dir(i, k); then derivative(i, k) = (df/dy dir_k + df/dp_k)_i.
  /// `upto` stops earlier, for the output samples: what is not evaluated is left as it was.
  template <typename Dir>
  void evaluate(double t, const double* y, Dir&& dir, Upto upto = Upto::plant) {
    const Dual time(t, Derivatives::Zero());
    for (long i = 0; i < n_; ++i) {
      q_(i) = Dual(y[i], Derivatives::Zero());
      qd_(i) = Dual(y[n_ + i], Derivatives::Zero());
      for (int k = 0; k < size_; ++k) {
        q_(i).derivatives()(k) = D_(i, k) = dir(i, k);
        qd_(i).derivatives()(k) = D_(n_ + i, k) = dir(n_ + i, k);
      }
    }
    if (task_) task_(time, ref_);
    if (upto == Upto::task) return;
    controller_(time, q_, qd_, ref_, tau_);
    for (long i = 0; i < n_; ++i) {
      tau_value_(i) = tau_(i).value();
      D_.row(2 * n_ + i) = tau_(i).derivatives().transpose();
    }
    if (upto == Upto::controller) return;
    if (!point_->at(t, y))
      point_->update(t, y, tau_value_, task_ ? Eigen::Vector2d(ref_.x(0).value(), ref_.x(1).value())
                                             : Eigen::Vector2d::Zero());
    accelerations();
  }
  /// evaluate with y unseeded. A pass that seeds none of the controller's or the task's parameters and keeps no
  /// direction for y (direction 0) then carries only the arm's parameters: the controller and the task are not
  /// run again when an earlier pass left the shared point at (t, y) (their values are the point's, their
  /// derivatives zero).
  void evaluate_parameters(double t, const double* y) {
    if (!parameters_only_ || !point_->at(t, y)) return evaluate(t, y, [](long, int) { return 0.0; });
    for (long i = 0; i < n_; ++i) {
      q_(i) = Dual(y[i], Derivatives::Zero());
      qd_(i) = Dual(y[n_ + i], Derivatives::Zero());
      tau_(i) = Dual(point_->tau()(i), Derivatives::Zero());
    }
    if (task_)
      for (int i = 0; i < 2; ++i) ref_.x(i) = Dual(point_->x_ref()(i), Derivatives::Zero());
    D_.setZero();
    accelerations();
  }
  /// Derivative k of component i of f = [qd, qdd] at the last evaluation.
  double derivative(long i, int k) const { return i < n_ ? qd_(i).derivatives()(k) : dqdd_(i - n_, k); }
  /// Derivative k of the controller's torque tau_i at the last evaluation.
  double tau_derivative(long i, int k) const { return tau_(i).derivatives()(k); }
  /// The joint angles, velocities and commanded torques of the last evaluation, with their derivatives.
  const DualVector& q() const { return q_; }
  const DualVector& qd() const { return qd_; }    ///< see q()
  const DualVector& tau() const { return tau_; }  ///< see q()
  /// The plant's arm on Dual, seeded along this pass's directions of the arm's parameters.
  const DualModel& model() const { return model_; }
  /// The commanded torques' values [N m] of the last evaluation that ran the controller.
  const VectorXd& tau_value() const { return tau_value_; }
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
  using Directions = Eigen::Matrix<double, Eigen::Dynamic, kMaxDirections>;

  /// dqdd = W [dq; dqd; dtau] with the point's W (the class comment's equation); the arm's parameters enter
  /// dtau through the inverse dynamics on Dual at the point's (q, qd, qdd), whose derivatives are d rnea / d theta.
  void accelerations() {
    if (arm_seeded_) {
      for (long i = 0; i < n_; ++i) {
        qc_(i) = Dual(q_(i).value(), Derivatives::Zero());
        qdc_(i) = Dual(qd_(i).value(), Derivatives::Zero());
        qddc_(i) = Dual(point_->qdd()(i), Derivatives::Zero());
      }
      const DualVector& r = rnea(model_, data_, qc_, qdc_, qddc_);
      for (long i = 0; i < n_; ++i) D_.row(2 * n_ + i) -= r(i).derivatives().transpose();
    }
    dqdd_.leftCols(size_).noalias() = point_->W().lazyProduct(D_.leftCols(size_));
  }

  int size_;
  long n_;
  DualModel model_;
  Data<Dual> data_;
  DualController controller_;
  DualTask task_;
  std::shared_ptr<PlantPoint> point_;
  bool arm_seeded_, parameters_only_;
  DualVector q_, qd_, tau_, qc_, qdc_, qddc_;
  VectorXd tau_value_;
  Directions D_;  // the directions of [q, qd, tau] (3n x kMaxDirections)
  Directions dqdd_;
  DualReference ref_;
  DualReference::Vector2 e_;
};

/// The dynamic closed loop with its derivatives: the sensitivities' right-hand side and Newton's Jacobian from
/// DualLoops, kMaxDirections directions per pass, all sharing one PlantPoint.
class DifferentiatedLoop final : public DynamicLoop {
 public:
  DifferentiatedLoop(const Modeld& model, const ControllerFunction& c, const TaskFunction& task, const Plant& plant,
                     const Options& o, const ControllerBlueprint& cb, const TaskBlueprint& tb,
                     std::vector<Parameter> ps, bool exact_jacobian)
      : DynamicLoop(model, c, task, plant, o), ps_(std::move(ps)), count_(static_cast<int>(parameter_count(ps_))),
        point_(std::make_shared<PlantPoint>(model)) {
    for (int first = 0; first < count_; first += kMaxDirections)
      sens_.push_back({first, std::make_unique<DualLoop>(model, cb, tb, ps_, point_, first,
                                                         std::min(kMaxDirections, count_ - first))});
    const int d = static_cast<int>(dim());
    if (exact_jacobian || (count_ > 0 && o.newton()))  // Newton's method on the augmented state needs it
      for (int first = 0; first < d; first += kMaxDirections)
        jac_.push_back({first, std::make_unique<DualLoop>(model, cb, tb, std::vector<Parameter>{}, point_, first,
                                                          std::min(kMaxDirections, d - first))});
  }

  int sensitivity_count() const override { return count_; }
  void sensitivity_scales(double* pbar) const override {
    for (const auto& p : ps_)
      for (long e = 0; e < p.size; ++e) pbar[p.offset + e] = p.scale;
  }
  /// s_j(t0) = d y0 / d p_j: unit vectors for the entries of q0 and qd0, zero for the rest.
  void sensitivity_initial(double* s0) const override {
    const long d = dim();
    std::fill_n(s0, d * count_, 0.0);
    for (const auto& p : ps_)
      if (p.group == Parameter::initial)
        for (long e = 0; e < p.size; ++e) s0[d * (p.offset + e) + (p.name == "qd0" ? n_ : 0) + e] = 1.0;
  }
  void sensitivity_rhs(double t, const double* y, const double* s, double* sdot) override {
    const long d = dim();
    for (auto& [first, loop] : sens_) {
      const int f = first;
      loop->evaluate(t, y, [&](long i, int k) { return s[d * (f + k) + i]; });
      for (int k = 0; k < kMaxDirections && f + k < count_; ++k)
        for (long i = 0; i < d; ++i) sdot[d * (f + k) + i] = loop->derivative(i, k);
    }
  }
  /// The state's rates from the sensitivities' passes, whose values are the plain run's: qd, and the accelerations
  /// of the plant's point there (the controller and the dynamics on double would only repeat them).
  void augmented_rhs(double t, const double* y, double* ydot) override {
    poll();
    sensitivity_rhs(t, y, y + dim(), ydot + dim());
    ++controller_calls;
    check_output(sens_.front().loop->tau_value(), "torque tau", t);
    std::copy_n(y + n_, n_, ydot);
    Eigen::Map<VectorXd>(ydot + n_, n_) = point_->qdd();
  }
  long tau_sensitivity_columns() const override { return options_.record_torques ? n_ * count_ : 0; }
  long error_sensitivity_columns() const override { return task_ ? 2 * count_ : 0; }
  /// At an output sample: d tau / dp_j = tau_y s_j + dtau/dp_j from the sensitivities' Dual pass, read at tau, and
  /// d error / dp_j = d x_ref / dp_j - J(q) (dq / dp_j) - dx/dp_j (the tip moves with the lengths L itself), from
  /// the tip's kinematics on the same pass. The pass runs the controller and the task alone (a sample needs no
  /// accelerations), and the task alone without record_torques.
  void record_sensitivity(double t, const double* y, const double* s, Result& r, long row) override {
    if (!options_.record_torques && !task_) return;
    const long d = dim();
    for (auto& [first, loop] : sens_) {
      const int f = first;
      loop->evaluate(t, y, [&](long i, int k) { return s[d * (f + k) + i]; },
                     options_.record_torques ? DualLoop::Upto::controller : DualLoop::Upto::task);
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
  std::shared_ptr<PlantPoint> point_;  // shared by the passes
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
