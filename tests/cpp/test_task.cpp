// Tasks: derivatives against finite differences of the position, the line's and the path's end conditions, the
// constant path velocity of the splined path and its passing through every point.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include <nrplanar/task.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::Vector2d;
using Ref = TaskReference<double>;

namespace {

/// max over t in [t0, t1] of the mismatch between xd, xdd and central differences of x, xd.
template <typename T>
double derivative_mismatch(const T& task, double t0, double t1, int samples = 400) {
  const double h = 1e-5;
  double worst = 0;
  for (int k = 0; k <= samples; ++k) {
    const double t = t0 + (t1 - t0) * k / samples;
    Ref r, rp, rm;
    task(t, r);
    task(t + h, rp);
    task(t - h, rm);
    worst = std::max(worst, ((rp.x - rm.x) / (2 * h) - r.xd).norm());
    worst = std::max(worst, ((rp.xd - rm.xd) / (2 * h) - r.xdd).norm());
  }
  return worst;
}

Eigen::Matrix<double, 2, Eigen::Dynamic> points() {
  Eigen::Matrix<double, 2, Eigen::Dynamic> P(2, 6);
  P << 1.0, 1.5, 2.0, 2.2, 1.8, 1.2,  //
      0.5, 1.2, 1.0, 0.3, -0.2, 0.0;
  return P;
}

}  // namespace

TEST_CASE("line: rest to rest with quintic timing") {
  const Vector2d a(1, 2), b(-0.5, 3);
  const LineTask<double> line = harness::line(a, b, 2.0, 0.5);
  Ref r;
  line(0.0, r);
  CHECK((r.x - a).norm() == 0.0);
  line(0.5, r);
  CHECK((r.x - a).norm() <= 1e-15);
  CHECK(r.xd.norm() == 0.0);
  line(2.5, r);
  CHECK((r.x - b).norm() <= 1e-15);
  CHECK(r.xd.norm() <= 1e-15);
  CHECK(r.xdd.norm() <= 1e-12);
  line(1.5, r);
  CHECK((r.x - (a + b) / 2).norm() <= 1e-15);
  CHECK(r.xd.norm() == Approx(15.0 / 8.0 * (b - a).norm() / 2.0));  // peak speed 15/8 of the mean
  CHECK(derivative_mismatch(line, 0.0, 3.0) <= 1e-6);
  // on the straight segment between a and b
  line(1.1, r);
  const Vector2d d = (b - a).normalized();
  CHECK(std::abs(d.x() * (r.x - a).y() - d.y() * (r.x - a).x()) <= 1e-15);
  CHECK_THROWS_AS(harness::line(a, b, 0.0), ParameterError);
  CHECK_THROWS_WITH(harness::line(a, b, 0.0), Catch::Contains("T: must be > 0"));
}

TEST_CASE("circle: radius and derivatives") {
  const CircleTask<double> c = harness::circle(Vector2d(1, 1), 0.3, 2.0, 0.5);
  for (double t : {0.0, 0.4, 1.7}) {
    Ref r;
    c(t, r);
    CHECK((r.x - Vector2d(1, 1)).norm() == Approx(0.3));
    CHECK(r.xd.norm() == Approx(0.6));
  }
  CHECK(derivative_mismatch(c, 0.0, 3.0) <= 1e-6);
  CHECK_THROWS_AS(harness::circle(Vector2d(0, 0), -1.0, 1.0), ParameterError);
}

TEST_CASE("splined path: constant path velocity, smooth start and stop, through every point") {
  const auto P = points();
  const double v = 0.4, ramp = 0.5;
  const SplinePathTask<double> path = harness::path(P, v, ramp, 0.2);
  const double T = path.duration();
  REQUIRE(T == Approx(0.2 + path.length() / v + ramp));

  // Constant path velocity on the constant segment, measured on the position by central differences.
  double worst_v = 0;
  const double h = 1e-5;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.2 + ramp + (T - 0.2 - 2 * ramp) * k / 1000.0;
    Ref rp, rm, r;
    path(t + h, rp);
    path(t - h, rm);
    path(t, r);
    worst_v = std::max(worst_v, std::abs((rp.x - rm.x).norm() / (2 * h) - v));
    worst_v = std::max(worst_v, std::abs(r.xd.norm() - v));
  }
  std::cout << "spline path: max | |dx/dt| - v | on the constant segment = " << worst_v << " m/s\n";
  CHECK(worst_v <= 1e-6);

  // Smooth start and stop.
  Ref r;
  for (double t : {0.0, 0.2, T, T + 1}) {
    path(t, r);
    CHECK(r.xd.norm() <= 1e-12);
    CHECK(r.xdd.norm() <= 1e-9);
  }
  path(0.0, r);
  CHECK((r.x - P.col(0)).norm() <= 1e-14);
  path(T, r);
  CHECK((r.x - P.col(P.cols() - 1)).norm() <= 1e-12);

  // Through every point: the reference passes each point at the arc length the table gives for it.
  double worst_p = 0;
  for (long k = 0; k < P.cols(); ++k) {
    path(path.time_at(path.arc_length_at_point(k)), r);
    worst_p = std::max(worst_p, (r.x - P.col(k)).norm());
  }
  std::cout << "spline path: max distance from the given points " << worst_p << " m\n";
  CHECK(worst_p <= 1e-9);

  // The length: the polygon through fine samples of the reference.
  double poly = 0;
  Ref prev;
  path(0.2, prev);
  for (int k = 1; k <= 20000; ++k) {
    path(0.2 + (T - 0.2) * k / 20000.0, r);
    poly += (r.x - prev.x).norm();
    prev = r;
  }
  CHECK(std::abs(poly - path.length()) <= 1e-6);

  // Derivatives over the whole motion, ramps included.
  CHECK(derivative_mismatch(path, 0.0, T + 0.5, 2000) <= 1e-5);
}

TEST_CASE("splined path: a short path and bad arguments") {
  Eigen::Matrix<double, 2, Eigen::Dynamic> P(2, 2);
  P << 0, 0.1, 0, 0;
  const SplinePathTask<double> path = harness::path(P, 1.0, 1.0);  // v t_ramp > length: the ramps meet
  CHECK(path.ramp() == Approx(0.1));
  CHECK(path.duration() == Approx(0.2));
  Ref r;
  path(0.1, r);
  CHECK(r.xd.norm() == Approx(1.0));
  CHECK(r.x(0) == Approx(0.05));

  Eigen::Matrix<double, 2, Eigen::Dynamic> one(2, 1);
  one << 0, 0;
  CHECK_THROWS_WITH(harness::path(one, 1.0, 0.1), Catch::Contains("points"));
  Eigen::Matrix<double, 2, Eigen::Dynamic> dup(2, 3);
  dup << 0, 1, 1, 0, 1, 1;
  CHECK_THROWS_WITH(harness::path(dup, 1.0, 0.1), Catch::Contains("coincide"));
  CHECK_THROWS_WITH(harness::path(P, 0.0, 0.1), Catch::Contains("v: must be > 0"));
  CHECK_THROWS_WITH(harness::path(P, 1.0, -0.1), Catch::Contains("t_ramp: must be >= 0"));
}

TEST_CASE("every task names the point it moves and its orientation part: phi held, or moved with quintic timing") {
  LineParams<double> p;
  p.x0 = Vector2d(1, 2);
  p.x1 = Vector2d(0, 1);
  p.T = 2.0;
  const LineTask<double> tip(p);
  p.link = 2;
  p.along = 0.3;
  p.phi = {0.5, 1.5};
  p.phi_T = 2.0;
  p.phi_t0 = 0.5;
  const LineTask<double> elbow(p);
  Ref a, b;
  tip(1.2, a);
  elbow(1.2, b);
  CHECK((a.link == -1 && !a.orientation));
  CHECK((b.link == 2 && b.along == 0.3 && b.orientation));
  CHECK((a.x == b.x && a.xd == b.xd && a.xdd == b.xdd));  // the target changes what moves, not the path
  elbow(0.4, b);
  CHECK((b.phi == 0.5 && b.phid == 0.0 && b.phidd == 0.0));
  elbow(1.5, b);
  CHECK(b.phi == Approx(1.0).epsilon(1e-15));
  CHECK(b.phid == Approx(15.0 / 8.0 * 1.0 / 2.0));  // the quintic's peak rate: 15/8 of the mean
  elbow(2.5, b);
  CHECK(b.phi == 1.5);
  CHECK((b.phid == 0.0 && b.phidd == 0.0));
  // phid and phidd against central differences of phi and phid
  const double h = 1e-5;
  double worst = 0;
  for (int k = 0; k <= 300; ++k) {
    const double t = 3.0 * k / 301;  // off the start and end of the move, where the jerk jumps
    Ref r, rp, rm;
    elbow(t, r);
    elbow(t + h, rp);
    elbow(t - h, rm);
    worst = std::max({worst, std::abs((rp.phi - rm.phi) / (2 * h) - r.phid),
                      std::abs((rp.phid - rm.phid) / (2 * h) - r.phidd)});
  }
  CHECK(worst <= 1e-6);

  PointParams<double> hold;
  hold.x = Vector2d(0.5, 0.5);
  hold.phi = {0.3};
  Ref r;
  const PointTask<double> held(hold);
  held(7.0, r);
  CHECK((r.orientation && r.phi == 0.3 && r.phid == 0.0 && r.phidd == 0.0));

  hold.phi = {0.1, 0.2, 0.3};
  CHECK_THROWS_WITH(PointTask<double>{hold}, Catch::Contains("phi: expected [] (no orientation), [phi0] or [phi0, phi1]"));
  hold.phi.clear();
  hold.link = -2;
  CHECK_THROWS_WITH(PointTask<double>{hold}, Catch::Contains("link: must be >= -1"));
  SplinePathParams<double> sp;
  sp.points = points();
  sp.phi = {1, 2, 3};
  CHECK_THROWS_WITH(SplinePathTask<double>{sp}, Catch::Contains("phi: expected"));
}
