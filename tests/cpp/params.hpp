// Short ways to fill the catalog's parameter structs in the tests: a line, a circle, a path, gains.
#pragma once

#include <Eigen/Dense>

#include <nrplanar/control.hpp>
#include <nrplanar/task.hpp>

namespace params {

using Eigen::Vector2d;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// A task-space controller's parameters with the gains kp, kv, the rest at their defaults.
template <typename P>
P gains(double kp, double kv) {
  P p;
  p.Kp = kp;
  p.Kv = kv;
  return p;
}

/// PD + gravity or computed torque to q_ref with the gains kp and kd (Kd or Kv).
template <typename P>
P joint(const Eigen::VectorXd& q_ref, double kp, double kd) {
  P p;
  p.q_ref = q_ref;
  p.Kp = kp;
  if constexpr (std::is_same_v<P, nrplanar::PdGravityParams<double>>) p.Kd = kd;
  else p.Kv = kd;
  return p;
}

inline nrplanar::LineTask<double> line(const Vector2d& a, const Vector2d& b, double T, double t0 = 0.0) {
  nrplanar::LineParams<double> p;
  p.x0 = a;
  p.x1 = b;
  p.T = T;
  p.t0 = t0;
  return nrplanar::LineTask<double>(p);
}

inline nrplanar::CircleTask<double> circle(const Vector2d& c, double radius, double omega, double theta0 = 0.0) {
  nrplanar::CircleParams<double> p;
  p.center = c;
  p.radius = radius;
  p.omega = omega;
  p.theta0 = theta0;
  return nrplanar::CircleTask<double>(p);
}

inline nrplanar::SplinePathTask<double> path(const Points& P, double v, double ramp, double t0 = 0.0) {
  nrplanar::SplinePathParams<double> p;
  p.points = P;
  p.v = v;
  p.t_ramp = ramp;
  p.t0 = t0;
  return nrplanar::SplinePathTask<double>(p);
}

inline nrplanar::PointTask<double> point(const Vector2d& x) {
  nrplanar::PointParams<double> p;
  p.x = x;
  return nrplanar::PointTask<double>(p);
}

}  // namespace params
