// Whole simulated contacts (world/contact.hpp inside a CVODE integration written here, BDF with root finding, as the
// simulator will do it): the stick/slip threshold of a 2-R arm pressing a floor against the statics J_p^T F =
// g - tau, computed independently (reference kinematics by AutoDiff, gravity from the potential energy's
// gradient); exact sticking without creep; the statics of a redundant 3-R arm at rest; the energy balance of a
// 10 s press-slide-stick-release run, E_arm + V_contact - W_control + W_dissipated + W_friction = const; the
// onset, release and stick/slip times CVODE's root finding reports against bisection on its dense output; a tip
// thrown through a wall meets the wall's crossing root (and one passing beyond the wall's end does not count).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <nrplanar/aba.hpp>
#include <nrplanar/rnea.hpp>
#include <nrplanar/world/contact.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::Vector2d;
using harness::AD1;
using harness::VecX;

namespace {

/// tau(t, q, qd) [N m]: the arm's own input.
using Control = std::function<void(double t, const VecX& q, const VecX& qd, VecX& tau)>;

/// A root CVODE reported: its time, the switching function and the direction; `bisected` is the time found by
/// bisection of the same function on CVODE's dense output over the last step.
struct Event {
  double t, bisected;
  int index, direction;
  VecX y;  ///< the state at t, as CVODE returns it
};

/// The closed loop of an arm, a controller and a Contact, integrated by CVODE (BDF, dense direct solver, root
/// finding, a restart at every root). y = (q, qd, z, W_control, W_dissipated, W_friction): the last three are the
/// integrals of qd . tau, of the contact's dissipation and of qd^T B qd.
class Run {
 public:
  Run(const Modeld& model, Contact<double>& contact, Control control, double rtol, double atol, int method = CV_BDF)
      : model_(model), contact_(contact), control_(std::move(control)), data_(model), n_(model.n()),
        m_(contact.size()), tau_(VecX::Zero(n_)) {
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VNew_Serial(dim(), ctx_);
    mem_ = CVodeCreate(method, ctx_);
    A_ = SUNDenseMatrix(dim(), dim(), ctx_);
    LS_ = SUNLinSol_Dense(y_, A_, ctx_);
    rtol_ = rtol;
    atol_ = atol;
  }
  ~Run() {
    CVodeFree(&mem_);
    SUNLinSolFree(LS_);
    SUNMatDestroy(A_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  long dim() const { return 2 * n_ + m_ + 3; }

  /// Integrates from (q0, qd0, z0) at t0 to t_end, sampling every dt; observer(t, y) at each sample.
  void integrate(const VecX& q0, const VecX& qd0, const VecX& z0, double t_end, double dt,
                 const std::function<void(double, const VecX&)>& observer = {}) {
    Eigen::Map<VecX> y(N_VGetArrayPointer(y_), dim());
    y << q0, qd0, z0, 0, 0, 0;
    REQUIRE(CVodeInit(mem_, &Run::rhs, 0.0, y_) == CV_SUCCESS);
    REQUIRE(CVodeSStolerances(mem_, rtol_, atol_) == CV_SUCCESS);
    REQUIRE(CVodeSetUserData(mem_, this) == CV_SUCCESS);
    REQUIRE(CVodeSetLinearSolver(mem_, LS_, A_) == CV_SUCCESS);
    REQUIRE(CVodeSetMaxNumSteps(mem_, 1000000) == CV_SUCCESS);
    REQUIRE(CVodeRootInit(mem_, contact_.roots(), &Run::roots) == CV_SUCCESS);
    if (observer) observer(0.0, y);
    double t = 0;
    for (long k = 1; k * dt <= t_end * (1 + 1e-12); ++k) {
      const double t_out = k * dt;
      for (;;) {
        const int flag = CVode(mem_, t_out, y_, &t, CV_NORMAL);
        REQUIRE(flag >= 0);
        if (flag != CV_ROOT_RETURN) break;
        record_roots(t);
        long nst = 0;
        CVodeGetNumSteps(mem_, &nst);
        steps_ += nst;
        REQUIRE(CVodeReInit(mem_, t, y_) == CV_SUCCESS);  // restart the multistep method at the kink
      }
      if (observer) observer(t, y);
    }
    long nst = 0;
    CVodeGetNumSteps(mem_, &nst);
    steps_ += nst;
  }

  const std::vector<Event>& events() const { return events_; }
  long steps() const { return steps_; }
  long rhs_calls() const { return rhs_calls_; }
  int pairs() const { return m_; }

  /// The state's parts.
  static VecX q(const VecX& y, int n) { return y.head(n); }

 private:
  static int rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void* user) {
    auto& r = *static_cast<Run*>(user);
    const int n = r.n_, m = r.m_;
    const Eigen::Map<const VecX> y(N_VGetArrayPointer(yv), r.dim());
    Eigen::Map<VecX> yd(N_VGetArrayPointer(ydv), r.dim());
    try {
      ++r.rhs_calls_;
      const VecX q = y.head(n), qd = y.segment(n, n);
      r.contact_.compute(q, qd, y.segment(2 * n, m));
      r.control_(t, q, qd, r.tau_);
      yd.head(n) = qd;
      yd.segment(n, n) = aba(r.model_, r.data_, q, qd, VecX(r.tau_ + r.contact_.tau()));
      yd.segment(2 * n, m) = r.contact_.zd();
      yd(2 * n + m) = qd.dot(r.tau_);
      yd(2 * n + m + 1) = r.contact_.dissipation();
      yd(2 * n + m + 2) = qd.dot(r.model_.B() * qd);
    } catch (...) {
      return -1;
    }
    return 0;
  }
  static int roots(sunrealtype, N_Vector yv, sunrealtype* g, void* user) {
    auto& r = *static_cast<Run*>(user);
    const Eigen::Map<const VecX> y(N_VGetArrayPointer(yv), r.dim());
    r.switching(y, g);
    return 0;
  }
  void switching(const Eigen::Ref<const VecX>& y, double* g) {
    contact_.compute(y.head(n_), y.segment(n_, n_), y.segment(2 * n_, m_));
    contact_.switching(Eigen::Map<VecX>(g, contact_.roots()));
  }
  /// Each root of the last return, and the same root found by bisection on the dense output of the last step.
  void record_roots(double t_root) {
    std::vector<int> found(contact_.roots());
    CVodeGetRootInfo(mem_, found.data());
    double tcur = 0, hlast = 0;
    CVodeGetCurrentTime(mem_, &tcur);
    CVodeGetLastStep(mem_, &hlast);
    N_Vector ky = N_VClone(y_);
    VecX g(contact_.roots());
    const auto g_at = [&](double s, int i) {
      REQUIRE(CVodeGetDky(mem_, s, 0, ky) == CV_SUCCESS);
      switching(Eigen::Map<const VecX>(N_VGetArrayPointer(ky), dim()), g.data());
      return g(i);
    };
    for (int i = 0; i < contact_.roots(); ++i) {
      if (!found[i]) continue;
      double lo = tcur - hlast, hi = t_root;
      const double g_lo = g_at(lo, i);
      for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++it) {
        const double mid = 0.5 * (lo + hi);
        ((g_at(mid, i) > 0) == (g_lo > 0) ? lo : hi) = mid;
      }
      events_.push_back({t_root, 0.5 * (lo + hi), i, found[i], Eigen::Map<const VecX>(N_VGetArrayPointer(y_), dim())});
    }
    N_VDestroy(ky);
  }

  const Modeld& model_;
  Contact<double>& contact_;
  Control control_;
  Data<double> data_;
  int n_, m_;
  VecX tau_;
  double rtol_, atol_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  std::vector<Event> events_;
  long steps_ = 0, rhs_calls_ = 0;
};

/// The arm's mechanical energy by the reference's link-by-link sums.
double arm_energy(const Modeld& model, const VecX& q, const VecX& qd) {
  return harness::kinetic_energy<double>(model, q, qd) + harness::potential_energy<double>(model, q);
}

/// g(q) = dV/dq by AutoDiff of the reference potential energy, one joint at a time.
VecX gravity_ref(const Modeld& model, const VecX& q) {
  VecX g(q.size());
  for (int j = 0; j < q.size(); ++j)
    g(j) = harness::potential_energy<AD1>(model, harness::along(q, VecX::Unit(q.size(), j))).derivatives()(0);
  return g;
}

/// J_p^T F for the material point p of link k, with the columns of J_p by AutoDiff of the reference kinematics.
VecX jacobian_transpose_times(const Modeld& model, const VecX& q, int k, const Vector2d& p, const Vector2d& F) {
  VecX out(model.n());
  for (int j = 0; j < model.n(); ++j) out(j) = F.dot(harness::material_rate(model, q, VecX::Unit(model.n(), j), k, p));
  return out;
}

/// Smooth 0 -> 1 over [0, T] (quintic, zero velocity and acceleration at both ends).
double blend(double t, double T) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

/// Elbow-down inverse kinematics of a 2-R arm: the joint angles that put the tip at x.
VecX ik2(const Modeld& model, const Vector2d& x) {
  const double l1 = model.L()(0), l2 = model.L()(1);
  const double c2 = (x.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2), q2 = -std::acos(c2);
  const double q1 = std::atan2(x.y(), x.x()) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  VecX q(2);
  q << q1, q2;
  return q;
}

World<double> floor_at(double y) {
  World<double> w;
  Segment<double> s;
  s.a << -3, y;
  s.b << 3, y;
  w.add(s);
  return w;
}

/// The 2-R arm pressing a floor with its tip at (0.45, y_w + r - F_n / k) at rest, z = 0, and the torque that
/// holds it there with a force (alpha mu F_n, F_n) of the floor on the arm, by the statics at that configuration.
struct Block {
  Modeld model = Modeld::uniform(2, 0.5, 1.0);
  ContactParams<double> p;
  double y_w = -0.6, Fn = 10.0;
  VecX q0;
  Vector2d point;  ///< the contact point at q0
  Block() {
    p.friction = 0.4;
    q0 = ik2(model, Vector2d(0.45, y_w + p.radius - Fn / p.stiffness));
    point = Vector2d(0.45, y_w);
  }
  VecX torque(double alpha) const {
    return gravity_ref(model, q0) -
           jacobian_transpose_times(model, q0, 1, point, Vector2d(alpha * p.friction * Fn, Fn));
  }
};

}  // namespace

TEST_CASE("a 2-R arm pressing a floor sticks below mu F_n without creeping and slides at |F_t| = mu F_n") {
  Block b;
  const World<double> world = floor_at(b.y_w);
  const VecX tau0 = b.torque(0.0);
  for (double alpha : {0.99, 1.01}) {
    Contact<double> contact(b.model, world, b.p);
    const VecX tau1 = b.torque(alpha);
    const double T = 2.0;  // slow enough to be quasi-static: the arm's modes are near 16 Hz
    Run run(b.model, contact, [&](double t, const VecX&, const VecX&, VecX& tau) {
      tau = tau0 + blend(t, T) * (tau1 - tau0);
    }, 1e-10, 1e-13);
    std::vector<VecX> states;
    std::vector<double> times;
    run.integrate(b.q0, VecX::Zero(2), VecX::Zero(1), 4.0, 0.01, [&](double t, const VecX& y) {
      times.push_back(t);
      states.push_back(y);
    });
    int slip_onsets = 0;
    for (const Event& e : run.events()) slip_onsets += e.index == 2 && e.direction < 0;
    const VecX& y_end = states.back();
    contact.compute(y_end.head(2), y_end.segment(2, 2), y_end.segment(4, 1));
    const auto& c = contact.pair(0);
    if (alpha < 1) {
      CHECK(slip_onsets == 0);
      CHECK(c.mode == ContactMode::stick);
      // at rest after the ramp: the statics J_p^T F = g(q) - tau by independent routes, and no creep
      const VecX lhs = jacobian_transpose_times(b.model, y_end.head(2), 1, c.point, c.force);
      const VecX rhs = gravity_ref(b.model, y_end.head(2)) - tau1;
      const double statics = (lhs - rhs).norm() / rhs.norm();
      double drift = 0, speed = 0;
      Data<double> d(b.model);
      fast_kinematics(b.model, d, states[300].head(2), VecX::Zero(2));
      const Vector2d x300 = d.x;
      for (std::size_t k = 300; k < states.size(); ++k) {  // from t = 3 s to 4 s
        fast_kinematics(b.model, d, states[k].head(2), states[k].segment(2, 2));
        drift = std::max(drift, (d.x - x300).norm());
        speed = std::max(speed, (d.J * states[k].segment(2, 2)).norm());
      }
      std::printf("stick at alpha = %.2f: |F_t| / (mu F_n) = %.6f, statics residual %.2e, tip drift over the last "
                  "second %.2e m, speed %.2e m/s; %ld steps, %ld rhs\n",
                  alpha, std::abs(c.friction.force) / c.bound, statics, drift, speed, run.steps(), run.rhs_calls());
      CHECK(std::abs(c.friction.force) / c.bound == Approx(alpha).epsilon(2e-3));
      CHECK(statics < 1e-8);
      CHECK(drift < 1e-12);
      CHECK(speed < 1e-10);
    } else {
      REQUIRE(slip_onsets >= 1);
      // it slides on: |F_t| = mu F_n exactly while it slips, and the tip has moved
      CHECK(c.mode == ContactMode::slip);
      CHECK(std::abs(c.friction.force) == Approx(c.bound).epsilon(1e-14));
      CHECK(std::abs(c.slip_velocity) > 1e-3);
      std::printf("slide at alpha = %.2f: slip from t = %.6f s, at t = 4 s v_t = %.3e m/s, |F_t| - mu F_n = %.1e N\n",
                  alpha, run.events().front().t, c.slip_velocity, std::abs(c.friction.force) - c.bound);
    }
  }
}

TEST_CASE("below the threshold an oscillating load leaves no drift: the arm returns to where it was") {
  // the drift of Dahl and LuGre under a vibrating load (Dupont et al. 2002) cannot happen here: in stick dz/dt = v_t
  Block b;
  const World<double> world = floor_at(b.y_w);
  Contact<double> contact(b.model, world, b.p);
  const VecX tau0 = b.torque(0.0), dtau = b.torque(1.0) - tau0;  // tau(alpha) is affine in alpha
  const double pi = 3.14159265358979323846;
  const auto alpha = [&](double t) {
    return t < 2 ? 0.5 * blend(t, 1.0) : t < 7 ? 0.5 + 0.4 * std::sin(2 * pi * 2 * (t - 2)) : 0.5;
  };
  Run run(b.model, contact, [&](double t, const VecX&, const VecX&, VecX& tau) { tau = tau0 + alpha(t) * dtau; },
          1e-10, 1e-13);
  // samples from t = 2 s (settled at alpha = 0.5) to 9 s (back at 0.5): the ball's centre c, its angle phi and
  // rate, its depth and the bristle
  struct Sample {
    double t, cx, phi, phid, depth, z;
  };
  std::vector<Sample> samples;
  double worst_ratio = 0;
  run.integrate(b.q0, VecX::Zero(2), VecX::Zero(1), 9.0, 0.01, [&](double t, const VecX& y) {
    contact.compute(y.head(2), y.segment(2, 2), y.segment(4, 1));
    const auto& c = contact.pair(0);
    if (c.bound > 0) worst_ratio = std::max(worst_ratio, std::abs(c.friction.trial) / c.bound);
    if (t > 2 - 1e-9) samples.push_back({t, c.centre.x(), y(0) + y(1), y(2) + y(3), c.depth, y(4)});
  });
  const Sample &a = samples.front(), &e = samples.back();
  // in stick dz/dt = v_t = t . v_c - phid (r - delta) with t = (-1, 0): the centre moves by
  // -(dz + (r - delta_a) dphi - integral of phid (delta - delta_a)), the bristle's give plus the rolling of a ball
  // whose radius r - delta breathes with the load; the last integral is small and taken by the trapezoidal rule
  double rolling = 0;
  for (std::size_t k = 1; k < samples.size(); ++k)
    rolling += 0.5 * (samples[k].t - samples[k - 1].t) *
               (samples[k].phid * (samples[k].depth - a.depth) + samples[k - 1].phid * (samples[k - 1].depth - a.depth));
  const double predicted = -((e.z - a.z) + (b.p.radius - a.depth) * (e.phi - a.phi) - rolling);
  std::printf("10 load cycles up to %.3f of the slip bound: the centre returns within %.1e m, the bristle within "
              "%.1e m; what it moved is the rolling of the ball to %.1e m\n",
              worst_ratio, std::abs(e.cx - a.cx), std::abs(e.z - a.z), std::abs((e.cx - a.cx) - predicted));
  CHECK(run.events().empty());
  CHECK(worst_ratio > 0.85);
  CHECK(worst_ratio < 1);
  CHECK(std::abs(e.z - a.z) < 1e-12);
  CHECK(std::abs(e.cx - a.cx) < 1e-9);
  CHECK(std::abs((e.cx - a.cx) - predicted) < 1e-12);
}

TEST_CASE("the torque at which the 2-R arm starts to slide makes |F_t| = mu F_n in its statics J_p^T F = g - tau") {
  Block b;
  const World<double> world = floor_at(b.y_w);
  Contact<double> contact(b.model, world, b.p);
  const VecX tau0 = b.torque(0.0), tau1 = b.torque(1.5);
  const double T = 20.0;  // a slow ramp up to 1.5 times the design's sliding torque
  const auto tau_at = [&](double t) { return VecX(tau0 + blend(t, T) * (tau1 - tau0)); };
  Run run(b.model, contact, [&](double t, const VecX&, const VecX&, VecX& tau) { tau = tau_at(t); }, 1e-11, 1e-14);
  run.integrate(b.q0, VecX::Zero(2), VecX::Zero(1), T, 0.01);
  const Event* onset = nullptr;
  for (const Event& e : run.events())
    if (e.index == 2 && e.direction < 0 && !onset) onset = &e;
  REQUIRE(onset);
  const double t_slip = onset->t;
  // the statics there: F from J_p^T F = g(q) - tau with q and tau at the onset, J_p and g by independent routes
  const VecX& y_onset = onset->y;
  const VecX q = y_onset.head(2);
  contact.compute(q, y_onset.segment(2, 2), y_onset.segment(4, 1));
  const auto& c = contact.pair(0);
  Eigen::Matrix2d JT;
  for (int i = 0; i < 2; ++i) JT.col(i) = jacobian_transpose_times(b.model, q, 1, c.point, Vector2d::Unit(i));
  const Vector2d F = JT.lu().solve(gravity_ref(b.model, q) - tau_at(t_slip));
  const double ratio = std::abs(F.x()) / (b.p.friction * F.y());
  // where the design (statics at q0, the arm held rigid) puts the threshold: blend(t) (1.5) = 1
  const double design = 1.5 * blend(t_slip, T);
  std::printf("slip onset at t = %.6f s: from the statics |F_t| / (mu F_n) = %.9f; the rigid design says %.6f "
              "(the bristle and the spring let the arm move %.1e rad)\n",
              t_slip, ratio, design, (q - b.q0).norm());
  CHECK(ratio == Approx(1.0).epsilon(1e-6));
  CHECK(design == Approx(1.0).epsilon(5e-3));
}

TEST_CASE("a redundant 3-R arm at rest on a wall: J_p^T F = g(q) - tau") {
  const Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  World<double> world;
  Segment<double> wall;  // a vertical wall at x = 0.9
  wall.a << 0.9, -1;
  wall.b << 0.9, 1;
  world.add(wall);
  ContactParams<double> p;
  Contact<double> contact(model, world, p);
  VecX q_ref(3);
  q_ref << 0.1, 0.2, 0.2;  // its tip lies beyond the wall: the PD presses it in
  Data<double> cd(model);
  const double Kp = 60, Kd = 8;
  Run run(model, contact, [&](double, const VecX& q, const VecX& qd, VecX& tau) {
    tau = gravity(model, cd, q) + Kp * (q_ref - q) - Kd * qd;
  }, 1e-10, 1e-13);
  VecX q0(3), y_end;
  q0 << 0.6, 0.5, 0.4;
  run.integrate(q0, VecX::Zero(3), VecX::Zero(1), 6.0, 0.5, [&](double, const VecX& y) { y_end = y; });
  const VecX q = y_end.head(3), qd = y_end.segment(3, 3);
  contact.compute(q, qd, y_end.segment(6, 1));
  const auto& c = contact.pair(0);
  REQUIRE(c.mode == ContactMode::stick);
  const VecX tau = gravity(model, cd, q) + Kp * (q_ref - q) - Kd * qd;
  const VecX lhs = jacobian_transpose_times(model, q, 2, c.point, c.force);
  const VecX rhs = gravity_ref(model, q) - tau;
  const double err = (lhs - rhs).norm() / rhs.norm();
  std::printf("3-R at rest on a wall: F = (%.4f, %.4f) N, |qd| = %.1e rad/s, statics residual %.2e\n", c.force.x(),
              c.force.y(), qd.norm(), err);
  CHECK(c.normal_force > 1);
  CHECK(err < 1e-6);
}

TEST_CASE("energy balance of a 10 s press, slide, stick and release run; root times against bisection") {
  const Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.1);  // with joint friction B = 0.1 I
  ContactParams<double> p;
  VecX q0(3);
  q0 << -0.9, 0.7, 0.6;
  Data<double> d(model);
  fast_kinematics(model, d, q0, VecX::Zero(3));
  const Vector2d x0 = d.x;
  const double y_w = x0.y() - p.radius - 0.03;  // 3 cm below the ball
  const World<double> world = floor_at(y_w);
  Contact<double> contact(model, world, p);
  // a tip impedance about a reference that goes 2 cm into the floor (about 10 N), sweeps +-0.1 m along it (stick
  // at the reversals, slide between) and lifts off at 8 s
  const double Kx = 500, Dx = 30, Dq = 0.5;
  const auto x_ref = [&](double t) {
    const double press = 0.05 * (blend(t - 0.5, 1.0) - blend(t - 8.0, 1.0));
    const double sweep = t > 1.5 ? 0.1 * std::sin(2 * 3.14159265358979 * 0.3 * (t - 1.5)) * blend(t - 1.5, 1.0) : 0.0;
    return Vector2d(x0.x() + sweep, x0.y() - press);
  };
  Data<double> cd(model);
  const auto control = [&](double t, const VecX& q, const VecX& qd, VecX& tau) {
    fast_kinematics(model, cd, q, qd);
    const Vector2d xd = cd.J * qd;
    tau = gravity(model, cd, q) + cd.J.transpose() * (Kx * (x_ref(t) - cd.x) - Dx * xd) - Dq * qd;
  };
  for (int method : {CV_BDF, CV_ADAMS}) {
    Run run(model, contact, control, 1e-11, 1e-13, method);
    const int n = 3, m = contact.size();
    double H0 = 0, worst = 0, scale = 0, W_diss = 0, W_ctrl = 0, F_max = 0;
    int stick_samples = 0, slip_samples = 0;
    run.integrate(q0, VecX::Zero(3), VecX::Zero(m), 10.0, 0.01, [&](double, const VecX& y) {
      const VecX q = y.head(n), qd = y.segment(n, n);
      contact.compute(q, qd, y.segment(2 * n, m));
      const double E = arm_energy(model, q, qd) + contact.potential_energy();
      const double H = E - y(2 * n + m) + y(2 * n + m + 1) + y(2 * n + m + 2);
      if (scale == 0) H0 = H;
      scale = std::max({scale, std::abs(E), std::abs(y(2 * n + m)), y(2 * n + m + 1)});
      worst = std::max(worst, std::abs(H - H0));
      W_ctrl = y(2 * n + m);
      W_diss = y(2 * n + m + 1);
      F_max = std::max(F_max, contact.force().norm());
      stick_samples += contact.pair(0).mode == ContactMode::stick;
      slip_samples += contact.pair(0).mode == ContactMode::slip;
    });
    double worst_root = 0;
    int onsets = 0, releases = 0, slips = 0, sticks = 0;
    for (const Event& e : run.events()) {
      worst_root = std::max(worst_root, std::abs(e.t - e.bisected));
      onsets += e.index == 0 && e.direction > 0;
      releases += e.index == 0 && e.direction < 0;
      slips += e.index == 2 && e.direction < 0;
      sticks += e.index == 2 && e.direction > 0;
    }
    std::printf("%s 10 s contact run: |H(t) - H(0)| <= %.2e J = %.2e of the energy scale %.3f J; work of control "
                "%.3f J, dissipated by contact %.3f J; max |F| %.2f N; %d onsets, %d releases, %d stick->slip, %d "
                "slip->stick, root times within %.1e s of bisection; %ld steps, %ld rhs\n",
                method == CV_BDF ? "BDF" : "Adams", worst, worst / scale, scale, W_ctrl, W_diss, F_max, onsets,
                releases, slips, sticks, worst_root, run.steps(), run.rhs_calls());
    CHECK(worst / scale < 1e-8);
    CHECK(worst_root < 1e-9);
    CHECK(onsets == 1);
    CHECK(releases == 1);
    CHECK(slips >= 3);
    CHECK(sticks >= 3);
    CHECK(stick_samples > 10);
    CHECK(slip_samples > 100);
    CHECK(F_max > 9);
    CHECK(W_diss > 0.1);
  }
}

TEST_CASE("thrown through a wall, the run meets the wall's crossing root; passing a wall's end is harmless") {
  const Modeld model = Modeld::uniform(1, 1.0, 1.0, 0.0, 0.0, 0.0);  // a horizontal plane: no gravity
  ContactParams<double> p;
  p.radius = 0.005;
  p.friction = 0;
  for (double top : {1.0, 0.3}) {  // the wall spans y in [-1, top]: the tip meets it, or passes above its end
    World<double> world;
    Segment<double> wall;
    wall.a << 0.9, -1;
    wall.b << 0.9, top;
    world.add(wall);
    Contact<double> contact(model, world, p);
    // 100 N m swing the tip into the wall at about 3 m/s: far too fast for a 5 mm ball to stop
    Run run(model, contact, [](double, const VecX&, const VecX&, VecX& tau) { tau(0) = -100; }, 1e-10, 1e-13);
    run.integrate(VecX::Constant(1, 0.6), VecX::Zero(1), VecX::Zero(1), 0.1, 0.01);
    const Event* crossing = nullptr;
    for (const Event& e : run.events())
      if (e.index == 3 && !crossing) crossing = &e;
    REQUIRE(crossing);
    int onsets = 0;
    for (const Event& e : run.events()) onsets += e.index == 0 && e.direction > 0 && e.t <= crossing->t;
    contact.compute(crossing->y.head(1), crossing->y.segment(1, 1), crossing->y.segment(2, 1));
    const auto& c = contact.pair(0);
    std::printf("tip swung at a wall up to y = %.1f: its line crossed at t = %.6f s, y = %.3f m, through the wall: %s "
                "(%d onsets seen before)\n", top, crossing->t, c.centre.y(), c.through ? "yes" : "no", onsets);
    CHECK(std::abs(c.centre.x() - 0.9) < 1e-9);
    CHECK(c.through == (top > 0.5));
  }
}
