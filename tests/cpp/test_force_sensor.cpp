// The tip force sensor (world/force_sensor.hpp) and joint_torques (world/joint_torques.hpp): the filter's state
// derivative and its step response integrated in closed form, the noise's determinism and statistics (mean,
// variance, independence of the axes and of consecutive samples, Gaussian tails), bad input; J_p^T F against
// the Jacobian of kinmodel and against AutoDiff of the reference kinematics, and against virtual work.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <nrplanar/kinmodel.hpp>
#include <nrplanar/world/force_sensor.hpp>
#include <nrplanar/world/joint_torques.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::Vector2d;
using harness::AD1;
using harness::VecX;

TEST_CASE("force sensor: parameters, the low-pass as an ODE state, readings") {
  ForceSensorParams<double> p;
  CHECK_NOTHROW(ForceSensor<double>(p));
  CHECK(ForceSensor<double>(p).states() == 0);
  const auto field_of = [](const ForceSensorParams<double>& bad) {
    try {
      ForceSensor<double> s(bad);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  ForceSensorParams<double> bad;
  bad.time_constant = -0.1;
  CHECK(field_of(bad) == "time_constant");
  bad = {};
  bad.noise = std::numeric_limits<double>::quiet_NaN();
  CHECK(field_of(bad) == "noise");
  bad = {};
  bad.seed = -1;
  CHECK(field_of(bad) == "seed");

  p.time_constant = 0.02;
  const ForceSensor<double> s(p);
  CHECK(s.states() == 2);
  const Vector2d F(3, -10), state(1, 2);
  CHECK((s.derivative(F, state) - (F - state) / 0.02).norm() < 1e-14);
  // the step response: s(t) = F (1 - exp(-t / T)) from rest; classical RK4 on the derivative against it
  Vector2d y = Vector2d::Zero();
  const double h = 1e-5;
  for (int k = 0; k < 5000; ++k) {
    const Vector2d k1 = s.derivative(F, y), k2 = s.derivative(F, y + h / 2 * k1), k3 = s.derivative(F, y + h / 2 * k2),
                   k4 = s.derivative(F, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  CHECK((y - F * (1 - std::exp(-0.05 / 0.02))).norm() < 1e-12);
  // readings: the filtered state, or without a filter the force itself; no noise by default
  CHECK(s.read(F, state, 5) == state);
  CHECK(ForceSensor<double>().read(F, state, 5) == F);
}

TEST_CASE("force sensor noise: deterministic per (seed, sample), Gaussian with the given deviation") {
  ForceSensorParams<double> p;
  p.noise = 0.5;
  p.seed = 42;
  const ForceSensor<double> s(p), same(p);
  p.seed = 43;
  const ForceSensor<double> other(p);
  CHECK(s.noise(7) == same.noise(7));
  CHECK(s.noise(7) == s.noise(7));
  CHECK(s.noise(7) != s.noise(8));
  CHECK(s.noise(7) != other.noise(7));
  CHECK(s.read(Vector2d(1, 1), Vector2d::Zero(), 7) == Vector2d(1, 1) + s.noise(7));
  // statistics over K samples: each bound is about 5 standard errors of its estimate
  const long K = 200000;
  double sum[2] = {0, 0}, sq[2] = {0, 0}, xy = 0, lag = 0, tail = 0, fourth = 0;
  Vector2d prev = s.noise(0);
  for (long k = 0; k < K; ++k) {
    const Vector2d e = s.noise(k) / p.noise;
    for (int i = 0; i < 2; ++i) {
      sum[i] += e(i);
      sq[i] += e(i) * e(i);
      fourth += std::pow(e(i), 4);
      tail += std::abs(e(i)) > 2;
    }
    xy += e.x() * e.y();
    if (k) lag += e.x() * prev.x();
    prev = e;
  }
  for (int i = 0; i < 2; ++i) {
    CHECK(std::abs(sum[i] / K) < 5 / std::sqrt(double(K)));          // mean 0
    CHECK(std::abs(sq[i] / K - 1) < 5 * std::sqrt(2.0 / K));         // variance 1
  }
  CHECK(std::abs(xy / K) < 5 / std::sqrt(double(K)));                // the axes are independent
  CHECK(std::abs(lag / K) < 5 / std::sqrt(double(K)));               // and consecutive samples
  CHECK(std::abs(fourth / (2 * K) - 3) < 5 * std::sqrt(96.0 / (2 * K)));  // kurtosis 3 (E x^8 = 105)
  const double p2 = 0.04550026389635842;  // P(|x| > 2) of a standard normal
  CHECK(std::abs(tail / (2 * K) - p2) < 5 * std::sqrt(p2 * (1 - p2) / (2 * K)));
}

TEST_CASE("joint_torques: J_p^T F against kinmodel's Jacobian, AutoDiff of the reference and virtual work") {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    const Modeld model = harness::random_model(n, rng);
    const VecX q = harness::random_vector(n, rng);
    const Vector2d F = harness::random_vector(2, rng, 20);
    Data<double> data(model);
    VecX tau(n);
    // the tip: J^T F with J from kinmodel (eq. 5)
    joint_torques(model, data, q, F, ArmPoint<double>{}, tau);
    Data<double> km(model);
    kinmodel(model, km, q, VecX::Zero(n));
    CHECK(harness::close(tau, VecX(km.J.transpose() * F), 1e-13, "joint_torques at the tip vs kinmodel J^T F", 1.0));
    // a point along link k: AutoDiff of the reference position joint_k + along (cos phi_k, sin phi_k)
    const int k = static_cast<int>(trial / 6) % n;
    const double along = 0.7 * model.L()(k);
    joint_torques(model, data, q, F, ArmPoint<double>{k, along}, tau);
    VecX expected(n);
    for (int j = 0; j < n; ++j) {
      const auto qa = harness::along(q, VecX::Unit(n, j));
      const Eigen::Matrix<AD1, 2, 1> p = harness::joint<AD1>(model, qa, k) +
                                         along * Eigen::Matrix<AD1, 2, 1>(cos(harness::angle<AD1>(qa, k)),
                                             sin(harness::angle<AD1>(qa, k)));
      expected(j) = p(0).derivatives()(0) * F.x() + p(1).derivatives()(0) * F.y();
    }
    CHECK(harness::close(tau, expected, 1e-13, "joint_torques on a link vs AutoDiff J_p^T F", 1.0));
    // virtual work: tau . dq = F . dp for a small dq (central, so to third order)
    const VecX dq = 1e-6 * harness::random_vector(n, rng, 1.0);
    const auto point = [&](const VecX& qq) {
      const double phi = qq.head(k + 1).sum();
      return Vector2d(harness::joint<double>(model, qq, k) + along * Vector2d(std::cos(phi), std::sin(phi)));
    };
    const double dW = F.dot(point(q + dq / 2) - point(q - dq / 2));
    // rounding of the positions (~1e-16 of the reach) over a displacement of ~1e-6 of it: ~1e-10 relative
    CHECK(std::abs(tau.dot(dq) - dW) <= 1e-8 * F.norm() * dq.norm() * model.L().sum());
  }
  const Modeld arm = Modeld::uniform(3);
  Data<double> data(arm);
  VecX tau(3);
  CHECK_THROWS_AS(joint_torques(arm, data, VecX::Zero(3), Vector2d(1, 0), ArmPoint<double>{3, 0.1}, tau),
                  ParameterError);
  VecX short_tau(2);
  CHECK_THROWS_AS(joint_torques(arm, data, VecX::Zero(3), Vector2d(1, 0), ArmPoint<double>{}, short_tau),
                  ParameterError);
}
