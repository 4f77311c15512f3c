// Redundancy-aware timing: the joint paths trace the tip path (1e-9 m), z = 0 is the minimum-norm solution (its
// joint velocity has no null-space part), the duration's AutoDiff gradient matches central finite differences, and
// the optimised path is never slower than the minimum-norm one.
#include <catch2/catch.hpp>
#include <nrplanar/timing/redundant_path.hpp>

using VecX = Eigen::VectorXd;

namespace {
// The paper's Fig. 3: four 0.45 m, 1 kg links along a spline through six points (python/nrplanar/runs/path4r.toml).
struct Fig3 {
  nrplanar::Modeld arm = nrplanar::Modeld::uniform(4, 0.45, 1.0);
  Eigen::Matrix<double, 2, Eigen::Dynamic> points = (Eigen::Matrix<double, 2, 6>() << 1.2, 1.0, 0.4, -0.1, 0.2, 0.7,
                                                     0.2, 0.8, 1.1, 0.8, 0.4, 0.5).finished();
  nrplanar::JointPath<double, 2> tip = nrplanar::spline_through(points);
  VecX q0 = (VecX(4) << 0.9, -0.7, -0.6, -0.5).finished();
  nrplanar::PathLimits<double> lim;
  Fig3() {
    lim.tau_max = (VecX(4) << 60, 35, 15, 5).finished();
    lim.qd_max = VecX::Constant(4, 3.0);
  }
};
}  // namespace

TEST_CASE("the joint paths trace the tip path, and z = 0 moves in the row space of J") {
  const Fig3 f;
  const nrplanar::NullSpacePath<double> paths(f.arm, f.tip, f.q0);
  const VecX p = VecX::LinSpaced(paths.parameters(), -0.5, 0.5);
  for (const VecX& params : {VecX(VecX::Zero(paths.parameters())), p}) {
    const auto path = paths.joint_path(params);
    CHECK(paths.tip_error(path) < 1e-9);
  }
  const auto min_norm = paths.joint_path(VecX::Zero(paths.parameters()));
  nrplanar::Data<double> data(f.arm);
  VecX q(4), dq(4), ddq(4);
  for (double s = 0.05; s < f.tip.s_end(); s += 0.37) {  // q' = J^+ x': no component in the null space of J
    min_norm.eval(s, q, dq, ddq);
    nrplanar::fast_kinematics(f.arm, data, q, VecX::Zero(4));
    const Eigen::Matrix<double, 4, 2> Jp = data.J.transpose() * (data.J * data.J.transpose()).inverse();
    const VecX null = dq - Jp * (data.J * dq);
    CHECK(null.norm() < 1e-6 * dq.norm());  // the spline between exact waypoints: O(h^3) in q'
  }
}

TEST_CASE("the AutoDiff gradient of the duration equals central finite differences") {
  const Fig3 f;
  nrplanar::NullSpaceOptions o;
  o.waypoints = 401;
  nrplanar::TimeOptimalOptions t;
  t.grid = 300;
  using AD = nrplanar::detail::DurationAD;
  const nrplanar::NullSpacePath<double> paths(f.arm, f.tip, f.q0, o);
  const auto arm_ad = f.arm.cast<AD>();
  const nrplanar::NullSpacePath<AD> paths_ad(arm_ad, f.tip, paths.start().cast<AD>(), o);
  const nrplanar::PathLimits<AD> lim_ad{f.lim.qd_max.cast<AD>(), f.lim.qdd_max.cast<AD>(), f.lim.tau_max.cast<AD>()};
  const int P = paths.parameters();
  const VecX p = 0.2 * VecX::LinSpaced(P, -1, 1);
  Eigen::Matrix<AD, Eigen::Dynamic, 1> pa(P);
  for (int k = 0; k < P; ++k) pa(k) = AD(p(k), AD::DerType::Unit(k));
  const AD T = nrplanar::detail::duration_of(arm_ad, paths_ad, pa, lim_ad, t);
  CHECK(T.value() == Approx(nrplanar::detail::duration_of(f.arm, paths, p, f.lim, t)).epsilon(1e-12));
  const double h = 1e-6;
  for (int k = 0; k < P; k += 3) {
    VecX a = p, b = p;
    a(k) -= h;
    b(k) += h;
    const double fd = (nrplanar::detail::duration_of(f.arm, paths, b, f.lim, t) -
                       nrplanar::detail::duration_of(f.arm, paths, a, f.lim, t)) / (2 * h);
    INFO("parameter " << k << ": AutoDiff " << T.derivatives()(k) << ", finite difference " << fd);
    CHECK(T.derivatives()(k) == Approx(fd).margin(1e-6).epsilon(1e-4));  // FD: O(h^2) and active-set kinks
  }
}

TEST_CASE("the optimised joint path is faster and never slower than the minimum-norm one") {
  const Fig3 f;
  nrplanar::NullSpaceOptions o;
  o.iterations = 6;
  nrplanar::TimeOptimalOptions t;
  t.grid = 400;
  const auto r = nrplanar::redundancy_aware_timing(f.arm, f.tip, f.q0, f.lim, t, o);
  INFO("minimum norm " << r.duration_min_norm << " s, optimised " << r.duration << " s");
  CHECK(r.duration < r.duration_min_norm);
  CHECK(r.duration == r.result.duration);
  CHECK(r.duration_min_norm == r.result_min_norm.duration);
  CHECK(r.tip_error < 1e-9);
  CHECK(r.iterations >= 1);
  // the start is the same configuration, on the tip path
  CHECK((r.result.q.row(0) - r.result_min_norm.q.row(0)).norm() < 1e-15);
}

TEST_CASE("bad settings of the self-motion are refused by name") {
  const Fig3 f;
  nrplanar::NullSpaceOptions o;
  o.basis = 0;
  CHECK_THROWS_WITH(nrplanar::NullSpacePath<double>(f.arm, f.tip, f.q0, o), Catch::Contains("basis: must be in [1, 32]"));
  o.basis = 9;  // 4 joints x 9 > 32 derivatives
  CHECK_THROWS_WITH(nrplanar::redundancy_aware_timing(f.arm, f.tip, f.q0, f.lim, {}, o),
                    Catch::Contains("36 parameters, at most 32"));
  const auto two = nrplanar::Modeld::uniform(2, 0.8);
  CHECK_THROWS_WITH(nrplanar::NullSpacePath<double>(two, f.tip, VecX::Zero(2)), Catch::Contains("at least 3 joints"));
  CHECK_THROWS_WITH(nrplanar::spline_through(Eigen::Matrix<double, 2, Eigen::Dynamic>(Eigen::Matrix2d::Ones())),
                    Catch::Contains("points 0 and 1 coincide"));
  const auto rows = nrplanar::catalog::describe<nrplanar::NullSpaceOptions>();
  CHECK(rows.size() == 5);
  CHECK(rows[0].name == "basis");
  const auto limits = nrplanar::catalog::describe<nrplanar::PathLimits<double>>();
  CHECK(limits[2].name == "tau_max");
  CHECK(limits[2].unit == "N m");
  CHECK(limits[2].type == nrplanar::catalog::Type::joints);
}

TEST_CASE("a tip path out of reach is refused naming where along it") {
  const Fig3 f;
  Eigen::Matrix<double, 2, Eigen::Dynamic> far(2, 3);
  far << 1.2, 1.5, 2.2, 0.2, 0.3, 0.4;  // the arm reaches 1.8 m
  const auto tip = nrplanar::spline_through(far);
  try {
    nrplanar::redundancy_aware_timing(f.arm, tip, f.q0, f.lim);
    FAIL("no error");
  } catch (const nrplanar::ParameterError& e) {
    INFO(e.what());
    CHECK(e.field() == "tip");
    CHECK_THAT(e.what(), Catch::Contains("cannot follow the tip path at s = ") && Catch::Contains("(waypoint "));
  }
}
