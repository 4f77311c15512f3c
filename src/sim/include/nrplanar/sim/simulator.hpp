/// @file sim/simulator.hpp
/// Closed-loop simulation of an n-R planar arm with SUNDIALS CVODES: dynamic (state q, qd; input tau from a
/// controller) and kinematic (state q; input qd from a closed-loop inverse-kinematics controller), with the plant's
/// limits, obstacles and contact (sim/plant.hpp) and the events they cause located by root finding.
///
/// Header-only: the simulator compiles in the translation unit that uses it, with that unit's flags, so that its
/// Eigen types always have the layout the caller's have. Link the SUNDIALS libraries (the CMake target
/// nrplanar::sim does).
#pragma once

#include <nrplanar/abi.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <nrplanar/aba.hpp>
#include <nrplanar/catalog.hpp>
#include <nrplanar/crba.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/task/reference.hpp>
#include <nrplanar/world/clearance.hpp>
#include <nrplanar/world/contact.hpp>

#include "integrator.hpp"
#include "options.hpp"
#include "plant.hpp"
#include "result.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

using Eigen::MatrixXd;
using Eigen::VectorXd;
/// The task's reference at one time (x_r [m], xd_r [m/s], xdd_r [m/s^2]) as the simulator passes it.
using Reference = TaskReference<double>;

/// x_r(t), xd_r(t), xdd_r(t): any task of include/nrplanar/task/, or a user function.
using TaskFunction = std::function<void(double t, Reference& ref)>;
/// tau(t, q, qd, ref) [N m]: the dynamic controller. Writes into tau (preallocated, dim n); may throw.
using ControllerFunction =
    std::function<void(double t, const VectorXd& q, const VectorXd& qd, const Reference& ref, VectorXd& tau)>;
/// qd(t, q, ref) [rad/s]: the kinematic controller of simulate_kinematic. Writes into qd (dim n); may throw.
using VelocityFunction = std::function<void(double t, const VectorXd& q, const Reference& ref, VectorXd& qd)>;

/// \brief The forward dynamics of the simulator: qdd = H^{-1} (tau - h - B qd - g) for one (q, qd, tau), by the
/// O(n) articulated-body algorithm (nrplanar::aba). Owns its workspace; allocation-free after construction.
class ForwardDynamics {
 public:
  /// Copies the model and sizes the workspace for it.
  explicit ForwardDynamics(const Modeld& model) : model_(model), data_(model_, Storage::linear) {}
  /// \param q [rad], qd [rad/s], tau [N m] (dim n each); writes qdd [rad/s^2] (dim n)
  void operator()(const VectorXd& q, const VectorXd& qd, const VectorXd& tau, VectorXd& qdd) {
    qdd = aba(model_, data_, q, qd, tau);
  }
  const Data<double>& data() const { return data_; }  ///< the workspace of the last call (aba's quantities)

 private:
  Modeld model_;
  Data<double> data_;
};

namespace detail {

using nrplanar::detail::fail;
using nrplanar::detail::num;

/// Thrown from a right-hand side when Options::interrupt asks the run to stop.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// The output times of checked options: t0, t0 + dt, ..., t_end, or the explicit ones.
inline std::vector<double> output_times(const Options& o) {
  if (!o.output_times.empty()) return o.output_times;
  const double span = o.t_end - o.t0;
  const long k_end = static_cast<long>(std::ceil(span / o.dt * (1 - 1e-12)));
  std::vector<double> out;
  out.reserve(k_end + 1);
  for (long k = 0; k < k_end; ++k) out.push_back(o.t0 + k * o.dt);
  if (out.empty() || o.t_end - out.back() >= o.resolution()) out.push_back(o.t_end);
  else out.back() = o.t_end;  // the last step would be shorter than the time axis resolves: end there
  return out;
}

inline void check_vector(const char* name, const VectorXd& v, long n) {
  if (v.size() != n)
    fail(name, "expected size " + std::to_string(n) + ", got " + std::to_string(v.size()));
  for (long i = 0; i < n; ++i)
    if (!std::isfinite(v(i))) fail(std::string(name) + "[" + std::to_string(i) + "]", "must be finite, got " + num(v(i)));
}

inline void check_output(const VectorXd& v, const char* what, double t) {
  for (long i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      throw Nonfinite(std::string("the controller returned a non-finite ") + what + "[" + std::to_string(i) +
                      "] = " + num(v(i)) + " at t = " + str17(t));
}

/// An event function of the plant: what it watches, and which joint.
struct Watch {
  enum Kind { saturation, stop_low, stop_high, velocity, clearance, lock, contact } kind;
  int joint;  ///< the joint; for `contact`, the switching function of Contact::switching
};

/// What the dynamic and kinematic closed loops share: the task, the plant's obstacles and reported limits, the
/// output rows, the event functions and the interrupt poll.
class ClosedLoop : public Integrable {
 public:
  ClosedLoop(const Modeld& model, const TaskFunction& task, const Plant& plant, const Options& o)
      : model_(model), kin_(model_, Storage::linear), n_(model.n()), task_(task), plant_(plant), options_(o),
        clear_(model_), started_(std::chrono::steady_clock::now()) {
    catalog::check(plant.limits, n_);
    catalog::check(plant.collision);
  }

  /// Sampled mode: run the controller once on the state at the tick and hold its output.
  virtual void tick(double t, const double* y) = 0;
  /// Writes output row `row` for (t, y); `tolerant` fills what cannot be evaluated with NaN instead of throwing.
  virtual void record(double t, const double* y, Result& r, long row, bool tolerant) = 0;
  virtual void allocate(Result& r, long rows) const = 0;
  /// Columns of Result::tau_sensitivity and error_sensitivity (differentiated runs), and their row at an output
  /// sample from the state y and its sensitivities s (Result::sensitivity's layout), after record() of that sample.
  virtual long tau_sensitivity_columns() const { return 0; }
  virtual long error_sensitivity_columns() const { return 0; }
  virtual void record_sensitivity(double /*t*/, const double* /*y*/, const double* /*s*/, Result& /*r*/,
                                  long /*row*/) {}
  /// At the start: the events already under way (a saturated joint, a joint on its stop), a collision.
  virtual void begin(double t, double* y, Result& r) = 0;
  /// After CVODE stopped at events: record them, apply impacts (y may change). A collision is left in collision().
  virtual void on_roots(double t, double* y, const std::vector<int>& found, Result& r) = 0;

  int root_count() const override { return static_cast<int>(watch_.size()); }

  bool sampled = false;
  long controller_calls = 0;
  bool interrupted = false;
  /// A collision found at the start or at an event: the link, the obstacle, the point on the link.
  struct Collision {
    int link = -1, obstacle = -1;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
  } collision;

 protected:
  /// Asks Options::interrupt every interrupt_interval of wall time; throws Interrupted when it says stop.
  void poll() {
    if (!options_.interrupt || (++polls_ & 31) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - started_).count() < options_.interrupt_interval) return;
    started_ = now;
    if (options_.interrupt()) {
      interrupted = true;
      throw Interrupted();
    }
  }

  void reference_at(double t) {
    if (task_) task_(t, ref_);
    else ref_ = Reference();
  }

  /// The columns every run fills: t, q, x, xd (from qd), the task's, the clearance.
  void record_common(double t, const VectorXd& q, const VectorXd& qd, Result& r, long row) {
    r.t(row) = t;
    r.q.row(row) = q.transpose();
    r.qd.row(row) = qd.transpose();
    fast_kinematics(model_, kin_, q, qd);
    r.x.row(row) = kin_.x.transpose();
    r.xd.row(row) = (kin_.J * qd).transpose();
    if (task_) {
      r.x_ref.row(row) = ref_.x.transpose();
      r.xd_ref.row(row) = ref_.xd.transpose();
      r.error.row(row) = (ref_.x - kin_.x).transpose();
    } else {
      for (auto* m : {&r.x_ref, &r.xd_ref, &r.error}) m->row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    if (plant_.world.size() > 0)
      r.clearance(row) = clearance(model_, kin_, plant_.world, plant_.collision.link_radius, clear_).distance;
  }

  void allocate_common(Result& r, long rows) const {
    r.t.resize(rows);
    r.q.resize(rows, n_);
    r.qd.resize(rows, n_);
    for (auto* m : {&r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error}) m->resize(rows, 2);
    r.clearance.resize(plant_.world.size() > 0 ? rows : 0);
  }

  /// The event functions every run has: reported stop crossings (kinematic), velocity limits, the clearance.
  void watch_common(bool stops) {
    const Limits& l = plant_.limits;
    if (stops)
      for (int i = 0; i < l.q_min.size(); ++i) {
        watch_.push_back({Watch::stop_low, i});
        watch_.push_back({Watch::stop_high, i});
      }
    for (int i = 0; i < l.qd_max.size(); ++i) watch_.push_back({Watch::velocity, i});
    if (plant_.world.size() > 0 && !plant_.contact) watch_.push_back({Watch::clearance, -1});
  }

  double watched(const Watch& w, const VectorXd& q, const VectorXd& qd) {
    const Limits& l = plant_.limits;
    switch (w.kind) {
      case Watch::stop_low: return q(w.joint) - l.q_min(w.joint);
      case Watch::stop_high: return l.q_max(w.joint) - q(w.joint);
      case Watch::velocity: return l.qd_max(w.joint) - std::abs(qd(w.joint));
      case Watch::clearance: {
        fast_kinematics(model_, kin_, q, qd);
        return clearance(model_, kin_, plant_.world, plant_.collision.link_radius, clear_).distance;
      }
      default: return 1.0;
    }
  }

  /// The events of the common watches that crossed (`found` from CVODE), recorded into r.
  void common_events(double t, const VectorXd& q, const std::vector<int>& found, Result& r) {
    for (std::size_t k = 0; k < watch_.size(); ++k) {
      if (!found[k]) continue;
      const Watch& w = watch_[k];
      const bool falling = found[k] < 0;
      switch (w.kind) {
        case Watch::stop_low:
        case Watch::stop_high:
          if (!stops_enforced_)
            r.events.push_back({t, falling ? Event::Kind::stop_contact : Event::Kind::stop_release, w.joint});
          break;
        case Watch::velocity:
          r.events.push_back({t, falling ? Event::Kind::velocity_limit : Event::Kind::velocity_ok, w.joint});
          break;
        case Watch::clearance:
          if (falling) collide(t, q, r);
          break;
        default: break;
      }
    }
  }

  void collide(double t, const VectorXd& q, Result& r) {
    fast_kinematics(model_, kin_, q, VectorXd::Zero(n_));
    const auto& c = clearance(model_, kin_, plant_.world, plant_.collision.link_radius, clear_);
    collision = {c.link, c.obstacle, c.link_point};
    r.events.push_back({t, Event::Kind::collision, c.link, c.obstacle, c.distance});
  }

  /// The events under way at the start, common to both loops.
  void begin_common(double t, const VectorXd& q, const VectorXd& qd, Result& r) {
    const Limits& l = plant_.limits;
    if (!stops_enforced_)
      for (int i = 0; i < l.q_min.size(); ++i)
        if (q(i) < l.q_min(i) || q(i) > l.q_max(i)) r.events.push_back({t, Event::Kind::stop_contact, i});
    for (int i = 0; i < l.qd_max.size(); ++i)
      if (std::abs(qd(i)) > l.qd_max(i)) r.events.push_back({t, Event::Kind::velocity_limit, i});
    if (plant_.world.size() > 0 && !plant_.contact) {
      fast_kinematics(model_, kin_, q, qd);
      if (clearance(model_, kin_, plant_.world, plant_.collision.link_radius, clear_).distance <= 0) collide(t, q, r);
    }
  }

  Modeld model_;
  Data<double> kin_;  // x and J of the output samples (of the last one recorded), the clearance's joint positions
  long n_;
  const TaskFunction& task_;
  const Plant& plant_;
  const Options& options_;
  Clearance<double> clear_;
  Reference ref_;
  std::vector<Watch> watch_;
  bool stops_enforced_ = false;

 private:
  std::chrono::steady_clock::time_point started_;
  unsigned polls_ = 0;
};

/// The dynamic closed loop: qdd = forward dynamics(q, qd, tau), tau = the controller's, saturated, plus the stops'
/// and the contact's J_p^T F. With a contact the state is y = (q, qd, z, W_n, W_t, E_d): the pairs' bristle
/// deflections, then the work of the normal and of the friction forces on the arm and the energy the contact
/// dissipated, integrated with the motion (to CVODE's tolerances) so that the Result's energy balance closes.
class DynamicLoop : public ClosedLoop {
 public:
  DynamicLoop(const Modeld& model, const ControllerFunction& c, const TaskFunction& task, const Plant& plant,
              const Options& o)
      : ClosedLoop(model, task, plant, o), controller_(c), fd_(model_),
        H_(model_, impacts(plant) ? Storage::full : Storage::linear), q_(n_), qd_(n_),
        tau_cmd_(VectorXd::Zero(n_)), tau_act_(VectorXd::Zero(n_)), tau_(VectorXd::Zero(n_)), qdd_(n_),
        unit_(VectorXd::Zero(n_)), locked_(n_, 0), lambda_(VectorXd::Zero(n_)),
        M_(MatrixXd::Zero(impacts(plant) ? n_ : 0, impacts(plant) ? n_ : 0)),
        R_(MatrixXd::Zero(impacts(plant) ? n_ : 0, impacts(plant) ? n_ : 0)), saturated_(n_, false) {
    const Limits& l = plant.limits;
    stops_enforced_ = l.stops();
    if (l.saturates() && !o.control_period)
      for (int i = 0; i < n_; ++i) watch_.push_back({Watch::saturation, i});
    watch_common(true);
    if (impacts(plant))
      for (int i = 0; i < n_; ++i) watch_.push_back({Watch::lock, i});
    if (plant.contact) {
      contact_ = std::make_unique<Contact<double>>(model_, plant.world, *plant.contact);
      m_ = contact_->size();
      z_ = VectorXd::Zero(m_);
      g_ = VectorXd::Zero(contact_->roots());
      for (int k = 0; k < contact_->roots(); ++k) watch_.push_back({Watch::contact, k});
    }
    for (const Watch& w : watch_) roots_need_dynamics_ |= w.kind == Watch::saturation || w.kind == Watch::lock;
    if (plant.force_sensor) {
      if (!contact_) fail("force_sensor", "needs a contact: the sensor measures the contact force at the tip");
      sensor_.emplace(*plant.force_sensor);
      if (plant.force_sensor->noise > 0 && !(o.control_period > 0))
        fail("noise", "force_sensor: noise needs a sampled controller (control_period > 0): white noise inside a "
                      "continuous right-hand side would defeat the solver's error control");
      ns_ = sensor_->states();
    }
  }

  /// Integrates the controller's internal states `states` (states_of the instance `controller` calls) with the
  /// arm; they must outlive the run.
  void controller_states(const ControllerStates& states) {
    states_ = states.size() ? &states : nullptr;
    kc_ = states.size();
    zc_rate_ = VectorXd::Zero(kc_);
  }

  /// The state at t0 from (q0, qd0): the contact's states and integrals at 0, the sensor's low-pass settled on the
  /// tip force at q0, qd0 (as if the arm had been there before), the controller's states at their initial values.
  VectorXd initial_state(const VectorXd& q0, const VectorXd& qd0) {
    VectorXd y = VectorXd::Zero(dim());
    y.head(n_) = q0;
    y.segment(n_, n_) = qd0;
    if (ns_) {
      load(y.data());
      y.segment<2>(sensor_offset()) = contact_->tip_force();
    }
    if (kc_) y.segment(sensor_offset() + ns_, kc_) = states_->initial;
    return y;
  }

  /// The contact's integrals after its tangential states: W_n, W_t, E_d.
  static constexpr int kContactIntegrals = 3;
  /// (q, qd), the contact's states and integrals, the sensor's low-pass, the controller's states.
  long dim() const override { return sensor_offset() + ns_ + kc_; }

  void rhs(double t, const double* y, double* ydot) override {
    poll();
    evaluate(t, y);
    Eigen::Map<VectorXd>(ydot, n_) = qd_;
    Eigen::Map<VectorXd>(ydot + n_, n_) = qdd_;
    if (contact_) contact_rates(ydot + 2 * n_);
    if (ns_) Eigen::Map<Eigen::Vector2d>(ydot + sensor_offset()) = sensor_->derivative(contact_->tip_force(), s_);
    if (kc_) Eigen::Map<VectorXd>(ydot + sensor_offset() + ns_, kc_) = zc_rate_;  // held between ticks if sampled
  }

  void tick(double t, const double* y) override {
    load(y);
    control(t);
    ++ticks_;
  }

  void root_directions(int* dir) const override {
    for (std::size_t k = 0; k < watch_.size(); ++k) {
      const auto kind = watch_[k].kind;
      const bool impact = plant_.limits.stop == Stop::impact && (kind == Watch::stop_low || kind == Watch::stop_high);
      dir[k] = impact || kind == Watch::clearance || kind == Watch::lock ? -1 : 0;
    }
  }

  void roots(double t, const double* y, double* g) override {
    // CVODE asks at every step: the controller and the dynamics only where a watch needs them (a torque limit's
    // command, a resting joint's constraint torque); the rest needs the state and the contact alone
    if (roots_need_dynamics_) evaluate(t, y);
    else load(y);
    if (contact_) contact_->switching(g_);
    for (std::size_t k = 0; k < watch_.size(); ++k) {
      const Watch& w = watch_[k];
      const Limits& l = plant_.limits;
      switch (w.kind) {
        case Watch::saturation: g[k] = l.tau_max(w.joint) - std::abs(tau_cmd_(w.joint)); break;
        case Watch::lock: g[k] = locked_[w.joint] ? locked_[w.joint] * lambda_(w.joint) : 1.0; break;
        case Watch::stop_low:
        case Watch::stop_high: g[k] = locked_[w.joint] ? 1.0 : watched(w, q_, qd_); break;
        case Watch::contact: g[k] = g_(w.joint); break;
        default: g[k] = watched(w, q_, qd_);
      }
    }
  }

  void begin(double t, double* y, Result& r) override {
    evaluate(t, y);
    const Limits& l = plant_.limits;
    for (int i = 0; i < l.tau_max.size(); ++i)
      if (std::abs(tau_cmd_(i)) > l.tau_max(i)) {
        saturated_[i] = true;
        r.events.push_back({t, Event::Kind::saturation_on, i});
      }
    for (int i = 0; i < l.q_min.size(); ++i) {
      const bool beyond = q_(i) < l.q_min(i) || q_(i) > l.q_max(i);
      if (beyond && l.stop == Stop::impact)
        fail("q0[" + std::to_string(i) + "]", "starts beyond its stop [" + num(l.q_min(i)) + ", " + num(l.q_max(i)) +
                                                  "]: impact stops need the joints inside");
      if (beyond) r.events.push_back({t, Event::Kind::stop_contact, i});
    }
    begin_common(t, q_, qd_, r);
    for (int i = 0; i < m_; ++i) {  // contacts under way (evaluate() computed them)
      const ContactPair<double>& c = contact_->pair(i);
      if (c.mode != ContactMode::separated)
        r.events.push_back({t, Event::Kind::contact_onset, c.link, c.obstacle, c.depth_rate});
    }
  }

  void on_roots(double t, double* y, const std::vector<int>& found, Result& r) override {
    load(y);
    const Limits& l = plant_.limits;
    for (std::size_t k = 0; k < watch_.size(); ++k) {
      if (!found[k]) continue;
      const Watch& w = watch_[k];
      const int i = w.joint;
      if (w.kind == Watch::saturation) {
        saturated_[i] = found[k] < 0;
        r.events.push_back({t, saturated_[i] ? Event::Kind::saturation_on : Event::Kind::saturation_off, i});
      } else if (w.kind == Watch::lock) {
        locked_[i] = 0;
        r.events.push_back({t, Event::Kind::stop_release, i});
      } else if ((w.kind == Watch::stop_low || w.kind == Watch::stop_high) && l.stop == Stop::impact) {
        impact(t, y, i, w.kind == Watch::stop_low ? 1 : -1, r);
      } else if (w.kind == Watch::stop_low || w.kind == Watch::stop_high) {
        r.events.push_back({t, found[k] < 0 ? Event::Kind::stop_contact : Event::Kind::stop_release, i});
      }
    }
    common_events(t, q_, found, r);
    if (contact_) contact_events(t, found, r);
  }

  void record(double t, const double* y, Result& r, long row, bool tolerant) override {
    load(y);
    try {
      if (!options_.record_torques) {  // the state alone: no controller or forward dynamics at the sample
        reference_at(t);
      } else {
        if (sampled) reference_at(t);
        else control(t);
        dynamics();
        r.tau.row(row) = tau_cmd_.transpose();
        if (r.tau_applied.cols()) r.tau_applied.row(row) = tau_act_.transpose();
        r.qdd.row(row) = qdd_.transpose();
        if (r.signals.cols()) {  // the controller's, of the call just made (or of the last tick, if sampled)
          signals_->read(signal_values_.data());
          r.signals.row(row) = signal_values_;
        }
      }
      if (contact_) {
        record_contact(y, r, row);
        r.measured_force.row(row) = (sampled ? measured_ : reading()).transpose();  // sampled: held since the tick
      }
    } catch (...) {
      if (!tolerant) throw;
      for (auto* m : {&r.tau, &r.tau_applied, &r.qdd, &r.signals, &r.contact_force, &r.contact_point,
                      &r.contact_pair_force, &r.contact_state, &r.contact_energy, &r.measured_force})
        if (m->cols()) m->row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    record_common(t, q_, qd_, r, row);  // after the controller: it has set the reference of time t
  }

  void allocate(Result& r, long rows) const override {
    allocate_common(r, rows);
    const long inputs = options_.record_torques ? n_ : 0;
    r.qdd.resize(rows, inputs);
    r.tau.resize(rows, inputs);
    r.tau_applied.resize(rows, plant_.limits.saturates() ? inputs : 0);
    r.signals.resize(rows, options_.record_torques ? signal_values_.size() : 0);
    r.signal_names = options_.record_torques && signals_ ? signals_->names : std::vector<std::string>{};
    const long c = contact_ ? rows : 0;
    r.contact_force.resize(c, contact_ ? 2 : 0);
    r.contact_point.resize(c, 2 * m_);
    r.contact_pair_force.resize(c, 2 * m_);
    r.contact_state.resize(c, m_);
    r.contact_energy.resize(c, contact_ ? 4 : 0);
    r.measured_force.resize(c, contact_ ? 2 : 0);
  }

 private:
  /// Where the sensor's low-pass starts in y (and, after it, the controller's states).
  long sensor_offset() const { return 2 * n_ + (contact_ ? m_ + kContactIntegrals : 0); }

  void load(const double* y) {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    qd_ = Eigen::Map<const VectorXd>(y + n_, n_);
    if (contact_) {  // the contact depends on the state alone: the controller may measure it
      z_ = Eigen::Map<const VectorXd>(y + 2 * n_, m_);
      contact_->compute(q_, qd_, z_);
    }
    if (ns_) s_ = Eigen::Map<const Eigen::Vector2d>(y + sensor_offset());
    zc_ = y + sensor_offset() + ns_;
  }

  /// The tip force the controller measures now (load() computed the contact): the true one, or the sensor's
  /// reading, with the noise of the current tick (noise needs a sampled run).
  Eigen::Vector2d reading() const {
    const Eigen::Vector2d F = contact_->tip_force();
    return sensor_ ? sensor_->read(F, s_, static_cast<std::uint64_t>(ticks_)) : F;
  }

  /// dz/dt, then the rates of W_n (the normal forces' power on the arm, -F_n d delta/dt summed), W_t (the friction
  /// forces', -f v_t) and E_d (the dissipation D_n + D_t), from the contact the last load() computed.
  void contact_rates(double* out) const {
    double normal = 0;
    for (int i = 0; i < m_; ++i) normal -= contact_->pair(i).normal_force * contact_->pair(i).depth_rate;
    Eigen::Map<VectorXd>(out, m_) = contact_->zd();
    out[m_] = normal;
    out[m_ + 1] = contact_->power() - normal;
    out[m_ + 2] = contact_->dissipation();
  }

  /// The contact events among the roots found (contact_ computed at the root's state): onset and release (g0),
  /// stick and slip (g2, unless the pair's onset or release is the same root: g2 jumps there), and a wall given
  /// way (g3 on the wall), which ends the run.
  void contact_events(double t, const std::vector<int>& found, Result& r) const {
    constexpr int per = Contact<double>::roots_per_pair;
    for (std::size_t k = 0; k < watch_.size(); ++k) {
      if (!found[k] || watch_[k].kind != Watch::contact) continue;
      const int fn = watch_[k].joint % per;
      const ContactPair<double>& c = contact_->pair(watch_[k].joint / per);
      if (fn == 0) {
        r.events.push_back({t, found[k] > 0 ? Event::Kind::contact_onset : Event::Kind::contact_release, c.link,
                            c.obstacle, c.depth_rate});
      } else if (fn == 2 && !found[k - 2]) {
        r.events.push_back({t, found[k] > 0 ? Event::Kind::stick : Event::Kind::slip, c.link, c.obstacle,
                            c.normal_force});
      } else if (fn == 3 && c.through) {
        throw std::runtime_error("link " + std::to_string(c.link + 1) + " passed through the wall (obstacle " +
                                 std::to_string(c.obstacle) + ") at (" + num(c.centre(0)) + ", " + num(c.centre(1)) +
                                 "): the contact is too soft for the load, or a step jumped across it (max_step)");
      }
    }
  }

  /// Row `row` of the contact's columns, from the contact load(y) computed.
  void record_contact(const double* y, Result& r, long row) const {
    r.contact_force.row(row) = contact_->force().transpose();
    for (int i = 0; i < m_; ++i) {
      const ContactPair<double>& c = contact_->pair(i);
      const bool apart = c.mode == ContactMode::separated;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      r.contact_point(row, 2 * i) = apart ? nan : c.point(0);
      r.contact_point(row, 2 * i + 1) = apart ? nan : c.point(1);
      r.contact_pair_force(row, 2 * i) = c.force(0);
      r.contact_pair_force(row, 2 * i + 1) = c.force(1);
      r.contact_state(row, i) = static_cast<double>(c.mode);
    }
    const double* w = y + 2 * n_ + m_;
    r.contact_energy.row(row) << w[0], w[1], w[2], contact_->potential_energy();
  }
  void control(double t) {
    reference_at(t);
    if (contact_) ref_.measured_force = measured_ = reading();  // the wrist sensor of the force controllers
    if (kc_) states_->set(zc_);
    controller_(t, q_, qd_, ref_, tau_cmd_);
    if (kc_) states_->rates(zc_rate_.data());
    ++controller_calls;
    check_output(tau_cmd_, "torque tau", t);
  }
  void evaluate(double t, const double* y) {
    load(y);
    if (!sampled) control(t);
    dynamics();
  }

  /// tau_act = the saturated command, tau = tau_act + the spring stops' torques, qdd from them, and the locked
  /// joints' constraint torques lambda (impact stops: a joint resting on its stop keeps qdd_i = 0).
  void dynamics() {
    const Limits& l = plant_.limits;
    if (l.saturates()) tau_act_ = tau_cmd_.cwiseMax(-l.tau_max).cwiseMin(l.tau_max);
    else tau_act_ = tau_cmd_;
    tau_ = tau_act_;
    if (l.stops() && l.stop == Stop::spring)
      for (int i = 0; i < n_; ++i) tau_(i) += stop_torque(l, i, q_(i), qd_(i));
    if (contact_) tau_ += contact_->tau();  // computed by load()
    fd_(q_, qd_, tau_, qdd_);
    int k = 0;
    for (int i = 0; i < n_; ++i) k += locked_[i] != 0;
    if (k == 0) return;
    // qdd is affine in tau: column j of H^-1 is the change of qdd with a unit torque at joint j.
    for (int a = 0, ia = 0; a < k; ++a, ++ia) {
      while (!locked_[ia]) ++ia;
      column(ia, R_.col(a));
      for (int b = 0, ib = 0; b < k; ++b, ++ib) {
        while (!locked_[ib]) ++ib;
        M_(b, a) = R_(ib, a);
      }
      lambda_(a) = -qdd_(ia);
    }
    // M lambda = -qdd_L (M a principal block of H^-1, positive definite): Cholesky in place, no allocation.
    Eigen::Ref<MatrixXd> Mk = M_.topLeftCorner(k, k);
    Eigen::LLT<Eigen::Ref<MatrixXd>> llt(Mk);
    auto lk = lambda_.head(k);
    llt.solveInPlace(lk);
    qdd_.noalias() += R_.leftCols(k) * lambda_.head(k);
    for (int a = k - 1, ia = n_ - 1; a >= 0; --a, --ia) {  // spread lambda back to the joints it belongs to
      while (!locked_[ia]) --ia;
      lambda_(ia) = lambda_(a);
      qdd_(ia) = 0.0;
    }
    for (int i = 0; i < n_; ++i)
      if (!locked_[i]) lambda_(i) = 0.0;
  }

  /// Column j of H^-1 at the current state: the acceleration a unit torque at joint j adds.
  template <typename Col>
  void column(int j, Col&& out) {
    unit_ = tau_;
    unit_(j) += 1.0;
    fd_(q_, qd_, unit_, out_);
    out = out_ - qdd_;
  }

  /// Joint i meets its stop with velocity qd_i (side +1: the lower stop, the joint moving down; -1 the upper): a
  /// generalised impulse H^-1 S^T Lambda on joint i and on the joints resting on their stops (S selects them) turns
  /// qd_i into -e qd_i and keeps the resting ones at rest. With no joint resting, this loses (1 - e^2) of the
  /// kinetic energy of the normal motion, qd_i^2 / (2 (H^-1)_ii). A rebound slower than rest_velocity rests on the
  /// stop instead (e = 0, and the joint is held there until its stop would have to pull).
  void impact(double t, double* y, int i, int side, Result& r) {
    const Limits& l = plant_.limits;
    const double v = qd_(i);
    if (v * side >= 0) return;  // not moving into the stop
    const bool rest = std::abs(l.restitution * v) < l.rest_velocity;
    std::vector<int> held{i};  // allocation, but only at an impact
    for (int j = 0; j < n_; ++j)
      if (locked_[j] && j != i) held.push_back(j);
    const int k = static_cast<int>(held.size());
    crba(model_, H_, q_);
    const Eigen::LLT<MatrixXd> llt(H_.H);
    MatrixXd HinvSt(n_, k);
    for (int a = 0; a < k; ++a) HinvSt.col(a) = llt.solve(VectorXd::Unit(n_, held[a]));
    MatrixXd A(k, k);
    VectorXd change(k);
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) A(a, b) = HinvSt(held[a], b);
      change(a) = (a == 0 ? -(rest ? 0.0 : l.restitution) * v : 0.0) - qd_(held[a]);
    }
    const double before = 0.5 * qd_.dot(H_.H * qd_);
    qd_ += HinvSt * A.llt().solve(change);
    for (int a = 0; a < k; ++a)
      if (a > 0 || rest) qd_(held[a]) = 0.0;  // exactly: these joints rest
    Eigen::Map<VectorXd>(y + n_, n_) = qd_;
    r.events.push_back({t, Event::Kind::impact, i, -1, before - 0.5 * qd_.dot(H_.H * qd_)});
    if (rest) {
      locked_[i] = side;
      r.events.push_back({t, Event::Kind::rest, i});
    }
  }

 public:
  /// Records the controller's `signals` (from signals_of the instance `controller` calls) at the output samples;
  /// they must outlive the run.
  void record_signals(const Signals& signals) {
    signals_ = signals.read ? &signals : nullptr;
    signal_values_ = Eigen::RowVectorXd::Zero(signals_ ? static_cast<long>(signals.names.size()) : 0);
  }

 private:
  const ControllerFunction& controller_;
  const Signals* signals_ = nullptr;
  Eigen::RowVectorXd signal_values_;  // the signals of one sample
  ForwardDynamics fd_;
  // Joint stops as impacts, the only part of the loop that needs n x n matrices (a linear Data otherwise).
  static bool impacts(const Plant& plant) { return plant.limits.stops() && plant.limits.stop == Stop::impact; }

  Data<double> H_;  // the inertia matrix at impacts
  VectorXd q_, qd_, tau_cmd_, tau_act_, tau_, qdd_, unit_, out_ = VectorXd::Zero(n_);
  std::vector<int> locked_;  // +1 resting on the lower stop, -1 on the upper, 0 free
  VectorXd lambda_;
  MatrixXd M_, R_;
  std::vector<bool> saturated_;
  std::unique_ptr<Contact<double>> contact_;  // with Plant::contact
  int m_ = 0;                                 // its pairs
  VectorXd z_, g_;                            // their bristle deflections; the switching functions
  std::optional<ForceSensor<double>> sensor_;  // with Plant::force_sensor
  int ns_ = 0;                                 // its states: 2 with a low-pass
  Eigen::Vector2d s_ = Eigen::Vector2d::Zero(), measured_ = Eigen::Vector2d::Zero();  // low-pass; last reading
  long ticks_ = 0;                             // ticks so far (the sensor's sample index)
  bool roots_need_dynamics_ = false;           // a watch reads the command or the constraint torques
  const ControllerStates* states_ = nullptr;   // the controller's internal states, if any
  long kc_ = 0;                                // their number
  const double* zc_ = nullptr;                 // their values in the state last loaded
  VectorXd zc_rate_;                           // their rates of the last controller call
};

/// The kinematic closed loop: the state is q, qd = the controller's (e.g. ClikControl).
class KinematicLoop final : public ClosedLoop {
 public:
  KinematicLoop(const Modeld& model, const VelocityFunction& c, const TaskFunction& task, const Plant& plant,
                const Options& o)
      : ClosedLoop(model, task, plant, o), controller_(c), q_(n_), qd_(VectorXd::Zero(n_)) {
    if (plant.limits.saturates()) fail("tau_max", "a kinematic run has no torques to limit");
    if (plant.contact) fail("contact", "a kinematic run has no forces: simulate the contact dynamically");
    if (plant.force_sensor) fail("force_sensor", "a kinematic run has no forces to measure");
    watch_common(true);
  }

  long dim() const override { return n_; }

  void rhs(double t, const double* y, double* ydot) override {
    poll();
    q_ = Eigen::Map<const VectorXd>(y, n_);
    if (!sampled) control(t);
    Eigen::Map<VectorXd>(ydot, n_) = qd_;
  }

  void tick(double t, const double* y) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    control(t);
  }

  void roots(double t, const double* y, double* g) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    if (!sampled && plant_.limits.qd_max.size()) control(t);
    for (std::size_t k = 0; k < watch_.size(); ++k) g[k] = watched(watch_[k], q_, qd_);
  }

  void root_directions(int* dir) const override {
    for (std::size_t k = 0; k < watch_.size(); ++k) dir[k] = watch_[k].kind == Watch::clearance ? -1 : 0;
  }

  void begin(double t, double* y, Result& r) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    if (!sampled) control(t);
    begin_common(t, q_, qd_, r);
  }

  void on_roots(double t, double* y, const std::vector<int>& found, Result& r) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    common_events(t, q_, found, r);
  }

  void record(double t, const double* y, Result& r, long row, bool tolerant) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    try {
      if (sampled) reference_at(t);
      else control(t);
    } catch (...) {
      if (!tolerant) throw;
      qd_.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    record_common(t, q_, qd_, r, row);
  }

  void allocate(Result& r, long rows) const override {
    allocate_common(r, rows);
    r.qdd.resize(rows, 0);
    r.tau.resize(rows, 0);
    r.tau_applied.resize(rows, 0);
  }

 private:
  void control(double t) {
    reference_at(t);
    controller_(t, q_, ref_, qd_);
    ++controller_calls;
    check_output(qd_, "joint velocity qd", t);
  }

  const VelocityFunction& controller_;
  VectorXd q_, qd_;
};

/// The result with `rows` rows, the first ones kept (it grows as the samples come, and shrinks to them at the end).
inline void resize_rows(Result& r, long rows) {
  r.t.conservativeResize(rows);
  if (r.clearance.size()) r.clearance.conservativeResize(rows);
  for (auto* m : {&r.q, &r.qd, &r.qdd, &r.tau, &r.tau_applied, &r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error,
                  &r.sensitivity, &r.tau_sensitivity, &r.error_sensitivity, &r.signals})
    m->conservativeResize(rows, m->cols());
  if (r.contact_force.cols())
    for (auto* m : {&r.contact_force, &r.contact_point, &r.contact_pair_force, &r.contact_state, &r.contact_energy,
                    &r.measured_force})
      m->conservativeResize(rows, m->cols());
}

/// Integrates `sys` from y over the output times, then calls `after` (if set) with the integrator at t_end; on
/// failure throws SimulationError (CollisionError for a collision) with everything recorded so far plus a last row
/// at the time the solver reached.
inline Result run(ClosedLoop& sys, VectorXd y, const Options& o,
                  const std::function<void(Integrator&, Result&)>& after = {}) {
  catalog::check(o);
  const std::vector<double> outs = output_times(o);
  const bool sampled = o.control_period > 0;
  sys.sampled = sampled;
  // Two times closer than a few spacings of the doubles at the run's largest |t| are one instant: output times
  // and ticks computed differently (k dt, k period) differ by such an amount where they should coincide.
  const double tie = o.resolution() / 16;
  auto same = [tie](double a, double b) { return std::abs(a - b) <= tie; };
  Result r;
  // Rows for the first samples, then twice as many each time they run out (up to all the output times and the
  // last state of a failed run): a long run's result takes memory as its samples come, not all up front.
  const long max_rows = static_cast<long>(outs.size()) + 1;
  sys.allocate(r, std::min<long>(max_rows, 1024));
  r.sensitivity.resize(r.t.size(), sys.dim() * sys.sensitivity_count());
  r.tau_sensitivity.resize(r.t.size(), sys.tau_sensitivity_columns());
  r.error_sensitivity.resize(r.t.size(), sys.error_sensitivity_columns());
  Eigen::RowVectorXd sens(r.sensitivity.cols());
  long row = 0;
  auto room = [&] {
    if (row >= r.t.size()) resize_rows(r, std::min<long>(2 * r.t.size(), max_rows));
  };
  double t = o.t0;
  long tick = 0;
  auto next_tick = [&] { return sampled ? o.t0 + static_cast<double>(tick) * o.control_period : o.t_end; };

  std::unique_ptr<Integrator> cv;
  auto finish_stats = [&] {
    if (cv) r.stats = cv->stats();
    r.stats.controller_calls = sys.controller_calls;
  };
  auto fail = [&](const std::string& why, int flag, std::exception_ptr cause) {
    room();
    if (row == 0 || r.t(row - 1) < t) {
      r.sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());  // not interpolated here
      r.tau_sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
      r.error_sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
      sys.record(t, y.data(), r, row++, true);
    }
    resize_rows(r, row);
    finish_stats();
    std::string solver = cv && flag != 0 && !sys.dead ? cv->message() : std::string();  // dead: the cause is ours
    if (flag == CV_TOO_MUCH_WORK && solver.empty()) solver = why;  // counted by the driver, not CVODES
    std::ostringstream os;
    os << "simulation failed at t = " << str17(t) << ": " << why;
    if (flag != 0) os << " (CVODE flag " << flag << (solver.empty() ? "" : ", " + solver) << ")";
    throw SimulationError(os.str(), t, flag, solver, std::move(r), std::move(cause), sys.interrupted);
  };
  auto collide = [&] {
    room();
    if (row == 0 || r.t(row - 1) < t) {
      r.sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());  // not interpolated here
      r.tau_sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
      r.error_sensitivity.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
      sys.record(t, y.data(), r, row++, true);
    }
    resize_rows(r, row);
    finish_stats();
    const auto& c = sys.collision;
    std::ostringstream os;
    os << "collision at t = " << str17(t) << ": link " << c.link + 1 << " touches obstacle " << c.obstacle
       << " at (" << c.point(0) << ", " << c.point(1) << ")";
    throw CollisionError(os.str(), t, std::move(r), c.link, c.obstacle, c.point);
  };
  // Failures of the controller, task or observer outside CVODE (ticks, events, output samples).
  auto guarded = [&](auto&& f) {
    try {
      f();
    } catch (const ParameterError&) {
      throw;  // a bad argument found at the start (a joint beyond an impact stop): the caller's to fix
    } catch (const std::exception& e) {
      fail(e.what(), 0, std::current_exception());
    }
  };

  if (sampled) {
    guarded([&] { sys.tick(t, y.data()); });
    ++tick;
  }
  guarded([&] { sys.begin(t, y.data(), r); });
  if (sys.collision.link >= 0) collide();
  cv = std::make_unique<Integrator>(sys, y, o, o.t0);
  const long max_ticks = sampled ? static_cast<long>((o.t_end - o.t0) / o.control_period) + 2 : 0;
  std::size_t next_out = 0;
  VectorXd y_out(y.size());
  // An output sample at tout, from the state y_at (the step's interpolation, or y itself at a stop).
  auto output = [&](double tout, const double* y_at) {
    const double reached = t;
    t = tout;  // a failure here ends the run on this sample (the partial result is the full one's first rows)
    room();
    guarded([&] { sys.record(tout, y_at, r, row, false); });
    if (sens.size()) {
      cv->interpolate_sensitivities(tout, sens.data());
      r.sensitivity.row(row) = sens;
      guarded([&] { sys.record_sensitivity(tout, y_at, sens.data(), r, row); });
    }
    ++row;
    bool go = true;
    if (o.observer) {
      finish_stats();
      guarded([&] { go = o.observer(r, row); });
    }
    const bool interrupted = go && o.interrupt && o.interrupt();
    if (!go || interrupted) {
      sys.interrupted = interrupted;
      fail(interrupted ? "interrupted" : "stopped by the observer", 0, nullptr);
    }
    t = reached;
  };
  long steps = 0;  // internal steps since the last output, tick or event
  // Every output at or before `until` (the time the integration reached; before it only, when `inclusive` is
  // false): by interpolation inside the last step, exactly at a stop (a tick, an event, t_end) where the state is y.
  auto outputs_until = [&](double until, bool at_stop, bool inclusive) {
    while (next_out < outs.size() &&
           (same(outs[next_out], until) ? inclusive : outs[next_out] < until)) {
      const double tout = outs[next_out++];
      if (at_stop && same(tout, until)) {
        output(tout, y.data());
      } else {
        cv->interpolate(tout, y_out);
        output(tout, y_out.data());
      }
      steps = 0;
    }
  };
  auto tick_due = [&] { return sampled && tick <= max_ticks && (t >= next_tick() || same(t, next_tick())); };
  int events_here = 0;  // event stops in a row without progress in time
  double last_event = std::numeric_limits<double>::quiet_NaN();
  while (next_out < outs.size()) {
    if (tick_due()) {  // the input changes here: the outputs at this instant show the new one
      guarded([&] { sys.tick(t, y.data()); });
      cv->reinit(t);
      ++tick;
      steps = 0;
      continue;
    }
    outputs_until(t, true, true);  // outputs at the current instant (the start, a tick)
    if (next_out == outs.size()) break;
    const double stop = std::min(next_tick(), o.t_end);
    sys.error = nullptr;
    sys.error_what.clear();
    const int flag = cv->step(stop, t);
    if (flag < 0) {  // an unrecoverable right-hand side is CV_RHSFUNC_FAIL, whatever CVODES made of it
      fail(!sys.error_what.empty() ? sys.error_what : Integrator::flag_name(flag), sys.dead ? CV_RHSFUNC_FAIL : flag,
           sys.error);
    }
    if (++steps > o.max_steps)
      fail("too much work (CV_TOO_MUCH_WORK): more than max_steps = " + std::to_string(o.max_steps) +
           " internal steps without an output sample, a tick or an event", CV_TOO_MUCH_WORK, nullptr);
    const bool at_stop = flag == CV_TSTOP_RETURN || flag == CV_ROOT_RETURN || same(t, stop);
    outputs_until(t, at_stop, !tick_due());
    if (flag == CV_ROOT_RETURN) {
      steps = 0;
      events_here = t == last_event ? events_here + 1 : 0;
      last_event = t;
      if (events_here > 100) fail("the events do not resolve: more than 100 at the same instant", 0, nullptr);
      guarded([&] { sys.on_roots(t, y.data(), cv->roots_found(), r); });
      if (sys.collision.link >= 0) collide();
      cv->reinit(t);
    }
  }
  resize_rows(r, row);
  finish_stats();
  if (after) guarded([&] { after(*cv, r); });
  return r;
}

}  // namespace detail

/// \brief Dynamic closed-loop simulation: qdd = forward dynamics(q, qd, tau), tau from `controller` (saturated and
/// with the stops' torques added when `plant` has limits, and the contact's J_p^T F when it has a contact).
/// \param task may be empty: the controller then gets a zero reference and the result's references are NaN.
/// \param q0 [rad], qd0 [rad/s] initial state (dim n)
/// \param plant limits, obstacles, contact and force sensor (none by default: the plain run)
/// \param signals what the controller reports, recorded at the samples (sim::signals_of; none by default)
/// \param states the controller's internal states, integrated with the arm (sim::states_of): a controller with
///        states (catalog::has_states, e.g. AdmittanceControl) needs them, or it runs with its states frozen at 0
/// \throws ParameterError for bad options, limits or sizes (naming them); SimulationError when the solver, the
///         controller or the task fails, CollisionError when a link touches an obstacle, each with the partial
///         result.
inline Result simulate(const Modeld& model, const ControllerFunction& controller, const TaskFunction& task,
                       const VectorXd& q0, const VectorXd& qd0, const Options& options = {},
                       const Plant& plant = {}, const Signals& signals = {}, const ControllerStates& states = {}) {
  const long n = model.n();
  detail::check_vector("q0", q0, n);
  detail::check_vector("qd0", qd0, n);
  if (!controller) detail::fail("controller", "is empty");
  detail::DynamicLoop sys(model, controller, task, plant, options);
  sys.record_signals(signals);
  sys.controller_states(states);
  return detail::run(sys, sys.initial_state(q0, qd0), options);
}

/// \brief Kinematic closed-loop simulation: the state is q, qd = `controller`(t, q, ref) (e.g. ClikControl).
/// The result's qd is the commanded velocity; qdd, tau and tau_applied have zero columns. The plant's obstacles
/// end the run at a collision; its joint and velocity limits are reported as events (nothing enforces them).
inline Result simulate_kinematic(const Modeld& model, const VelocityFunction& controller, const TaskFunction& task,
                                 const VectorXd& q0, const Options& options = {}, const Plant& plant = {}) {
  detail::check_vector("q0", q0, model.n());
  if (!controller) detail::fail("controller", "is empty");
  detail::KinematicLoop sys(model, controller, task, plant, options);
  return detail::run(sys, q0, options);
}

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
