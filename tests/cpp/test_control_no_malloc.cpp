// No heap allocation at call time in the controllers, criteria and tasks once they are built, fixed and dynamic N.
#include "no_malloc.hpp"  // first: before any Eigen include

#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/task.hpp>

using namespace nrplanar;

namespace {
template <int N>
void check_all(int n) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto model = Model<double, N>::uniform(n, 0.5, 2.0, 0.1, 0.3);
  const Vector q = Vector::LinSpaced(n, 0.2, 0.7), qd = Vector::LinSpaced(n, -0.5, 0.4);
  Vector tau = Vector::Zero(n), grad = Vector::Zero(n);
  TaskReference<double> ref;
  ref.x << 0.5, 0.8;
  ref.xd << 0.1, -0.2;
  ref.xdd << 0.3, 0.1;

  PdGravityParams<double, N> pp;
  pp.q_ref = q;
  pp.Kp = 10.0;
  pp.Kd = 2.0;
  ComputedTorqueParams<double, N> cp;
  cp.q_ref = q;
  auto with_null = [&](auto p) {
    p.null_damping = 2.0;
    p.criterion_gain = 0.5;
    p.criterion = gradient_of(Manipulability<double, N>(model));
    return p;
  };
  JointLimitDistanceParams<double, N> lp;
  lp.q_min = Vector::Constant(n, -2.0);
  lp.q_max = Vector::Constant(n, 2.0);
  MinimumTorqueParams<double, N> mp;
  mp.torque_damping = 1.0;
  ClikParams<double, N> kp;
  kp.criterion_gain = 0.5;
  kp.criterion = gradient_of(Manipulability<double, N>(model));
  PdGravityControl<double, N> pd(model, pp);
  ComputedTorqueControl<double, N> ct(model, cp);
  PseudoinverseControl<double, N> pinv(model, with_null(PseudoinverseParams<double, N>()));
  DampedLeastSquaresControl<double, N> dls(model, with_null(DampedLeastSquaresParams<double, N>()));
  OperationalSpaceControl<double, N> osc(model, with_null(OperationalSpaceParams<double, N>()));
  MinimumTorqueControl<double, N> mt(model, mp);
  ClikControl<double, N> clik(model, kp);
  ImpedanceControl<double, N> imp(model, with_null(ImpedanceParams<double, N>()));
  HybridForceControl<double, N> hyb(model, with_null(HybridForceParams<double, N>()));
  AdmittanceControl<double, N> adm(model, with_null(AdmittanceParams<double, N>()));
  World<double> world;
  Circle<double> disk;
  disk.center << 0.4, 1.0;
  disk.radius = 0.1;
  world.add(disk);
  TaskPriorityParams<double, N> tpp = with_null(TaskPriorityParams<double, N>());
  tpp.obstacles = world;
  tpp.activation = 10.0;  // the clearance level always active
  tpp.posture = q;
  tpp.posture_Kp = 1.0;
  TaskPriorityControl<double, N> tp(model, tpp);
  tpp.projection = TaskPriorityParams<double, N>::Projection::dynamically_consistent;
  TaskPriorityControl<double, N> tp_dyn(model, tpp);
  SnsParams<double, N> snp = with_null(SnsParams<double, N>());
  snp.q_min = Vector::Constant(n, 0.3);  // tight: rows saturate
  snp.q_max = Vector::Constant(n, 0.6);
  snp.qd_max = Vector::Constant(n, 0.5);
  SnsControl<double, N> sns(model, snp);
  snp.tau_max = Vector::Constant(n, 5.0);
  SnsControl<double, N> sns_tau(model, snp);
  const double z[4] = {0.01, -0.02, 0.1, 0.05};
  double zdot[4];
  Manipulability<double, N> man(model);
  ConditionNumber<double, N> cond(model);
  DynamicManipulability<double, N> dyn(model);
  JointLimitDistance<double, N> lim(model, lp);
  SplinePathParams<double> sp;
  sp.points.resize(2, 4);
  sp.points << 0.0, 0.5, 1.0, 1.2, 0.0, 0.4, 0.1, 0.6;
  sp.v = 0.3;
  sp.t_ramp = 0.5;
  const SplinePathTask<double> path(sp);
  LineParams<double> lip;
  lip.x0 << 0, 0;
  lip.x1 << 1, 1;
  lip.T = 2.0;
  const LineTask<double> line(lip);
  CircleParams<double> cip;
  cip.center << 0, 0;
  cip.radius = 0.5;
  const CircleTask<double> circle(cip);
  PointParams<double> pop;
  pop.x << 1, 0;
  const PointTask<double> point(pop);
  lip.link = 2;
  lip.along = 0.1;
  lip.phi = {0.2, 1.0};
  const LineTask<double> turning(lip);  // a point task with a moving orientation

  // the tip, a point on link 1, the tip with the orientation, a point with the orientation (m = 2, 2, 3, 3)
  TaskReference<double> refs[4] = {ref, ref, ref, ref};
  refs[1].link = refs[3].link = 1;
  refs[1].along = refs[3].along = 0.2;
  refs[2].orientation = refs[3].orientation = true;
  refs[2].phi = refs[3].phi = 0.9;

  NoMalloc guard;
  REQUIRE_NOTHROW(pd.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(ct.compute(0.0, q, qd, ref, tau));
  for (const auto& r : refs) {
    REQUIRE_NOTHROW(pinv.compute(0.0, q, qd, r, tau));
    REQUIRE_NOTHROW(dls.compute(0.0, q, qd, r, tau));
    REQUIRE_NOTHROW(osc.compute(0.0, q, qd, r, tau));
    REQUIRE_NOTHROW(mt.compute(0.0, q, qd, r, tau));
    REQUIRE_NOTHROW(clik.compute(0.0, q, r, tau));
  }
  REQUIRE_NOTHROW(imp.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(hyb.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(adm.set_states(z));
  REQUIRE_NOTHROW(adm.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(adm.state_rates(zdot));
  for (int r = 0; r < 2; ++r) {  // the tip and a point on link 1 (m = 2)
    REQUIRE_NOTHROW(tp.compute(0.0, q, qd, refs[r], tau));
    REQUIRE_NOTHROW(tp_dyn.compute(0.0, q, qd, refs[r], tau));
    REQUIRE_NOTHROW(sns.compute(0.0, q, qd, refs[r], tau));
    REQUIRE_NOTHROW(sns_tau.compute(0.0, q, qd, refs[r], tau));
  }
  CHECK(tp.levels() >= 2);
  CHECK(sns.saturated() > 0);
  REQUIRE_NOTHROW(man.gradient(q, grad));
  REQUIRE_NOTHROW(cond.gradient(q, grad));
  REQUIRE_NOTHROW(dyn.gradient(q, grad));
  REQUIRE_NOTHROW(lim.gradient(q, grad));
  for (double t : {0.0, 0.3, 1.0, 2.5, 10.0}) {
    REQUIRE_NOTHROW(path(t, ref));
    REQUIRE_NOTHROW(line(t, ref));
    REQUIRE_NOTHROW(circle(t, ref));
    REQUIRE_NOTHROW(point(t, ref));
    REQUIRE_NOTHROW(turning(t, ref));
  }
  CHECK(tau.allFinite());
}
}  // namespace

TEST_CASE("the guard catches an allocation") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("controllers, criteria and tasks allocate nothing at call time, fixed N") { check_all<5>(5); }

TEST_CASE("controllers, criteria and tasks allocate nothing at call time, dynamic N") {
  for (int n : {3, 12}) check_all<Eigen::Dynamic>(n);
}
