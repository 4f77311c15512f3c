// The force sensor in the simulator (Plant::force_sensor): its low-pass state against the filter integrated
// independently over the recorded contact force (exact for a force linear between dense samples), the noise of a
// sampled run equal to ForceSensor::noise of each tick, the force controllers fed with the reading, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <nrplanar/control.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include "harness.hpp"
#include "harness_sim.hpp"

using namespace nrplanar;
using harness::tight;
using harness::wrap;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {


/// A 3-R arm whose tip ball starts 5 mm from a vertical wall, and an impedance reference 1 cm into it.
struct Press {
  Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  VectorXd q0 = (VectorXd(3) << -0.6, 1.2, 0.9).finished();
  sim::Plant plant;
  PointTask<double> point;
  sim::TaskFunction task;
  Press() : point(target(model, q0)) {
    ContactParams<double> contact;
    const double x_wall = harness::joint<double>(model, q0, 3).x() + contact.radius + 0.005;
    Segment<double> s;
    s.a << x_wall, -1;
    s.b << x_wall, 1;
    plant.world.add(s);
    plant.contact = contact;
    task = [this](double t, sim::Reference& r) { point(t, r); };
  }
  static PointParams<double> target(const Modeld& model, const VectorXd& q0) {
    PointParams<double> p;
    p.x = harness::joint<double>(model, q0, 3) + Vector2d(0.015, 0);
    return p;
  }
  sim::Result run(const sim::Options& o, const sim::Plant& with) const {
    ImpedanceParams<double> ip;
    ip.null_damping = 5;
    return sim::simulate(model, wrap(ImpedanceControl<double>(model, ip)), task, q0, VectorXd::Zero(3), o, with);
  }
};


}  // namespace

TEST_CASE("force sensor in a run: the low-pass of the tip force, from its settled value at t0") {
  const Press s;
  sim::Plant plant = s.plant;
  ForceSensorParams<double> sp;
  sp.time_constant = 0.05;
  plant.force_sensor = sp;
  // s' = (F - s) / T over each sample interval with F taken linear between the samples, in closed form: the
  // difference from the recorded reading is that interpolation's error, second order in the sample interval
  const auto worst_at = [&](double h, double& peak) {
    const sim::Result r = s.run(tight(1.0, h), plant);
    const double T = sp.time_constant, decay = std::exp(-h / T);
    Vector2d f = r.contact_force.row(0).transpose();  // the tip ball is the only contact: the tip force
    CHECK(r.measured_force.row(0).transpose() == f);    // settled at t0
    double worst = 0;
    peak = 0;
    for (long k = 1; k < r.size(); ++k) {
      const Vector2d F0 = r.contact_force.row(k - 1).transpose(), F1 = r.contact_force.row(k).transpose();
      const Vector2d b = (F1 - F0) / h;
      f = F0 + b * h - b * T + (f - F0 + b * T) * decay;
      worst = std::max(worst, (r.measured_force.row(k).transpose() - f).norm());
      peak = std::max(peak, F1.norm());
    }
    return worst;
  };
  double peak = 0;
  const double coarse = worst_at(4e-4, peak), fine = worst_at(1e-4, peak);
  std::printf("sensor low-pass: |recorded - integrated| <= %.1e N (samples 0.4 ms), %.1e N (0.1 ms) of %.2f N\n",
              coarse, fine, peak);
  CHECK(peak > 5);
  CHECK(fine < coarse / 12);  // 16 for a second-order error
  CHECK(fine < 1e-4 * peak);
}

TEST_CASE("force sensor, sampled: each tick reads the force plus ForceSensor::noise of that tick") {
  const Press s;
  sim::Options o = tight(1.0, 0.01);
  o.control_period = 0.01;
  const sim::Result clean = s.run(o, s.plant);  // impedance control does not use the reading: the same motion
  sim::Plant plant = s.plant;
  ForceSensorParams<double> sp;
  sp.noise = 0.5;
  sp.seed = 11;
  plant.force_sensor = sp;
  const sim::Result noisy = s.run(o, plant);
  const ForceSensor<double> sensor(sp);
  REQUIRE(noisy.size() == clean.size());
  double worst = 0;
  for (long k = 0; k < noisy.size(); ++k) {  // output k follows tick k
    const Vector2d diff = (noisy.measured_force.row(k) - clean.measured_force.row(k)).transpose();
    worst = std::max(worst, (diff - sensor.noise(static_cast<std::uint64_t>(k))).norm());
  }
  CHECK(noisy.q == clean.q);
  CHECK(worst < 1e-12);
  CHECK((noisy.measured_force - clean.measured_force).norm() > 1);
}

TEST_CASE("force sensor: a hybrid force loop closed on the filtered reading still holds its force") {
  const Press s;
  sim::Plant plant = s.plant;
  plant.contact->friction = 0;
  ForceSensorParams<double> sp;
  sp.time_constant = 0.01;
  plant.force_sensor = sp;
  HybridForceParams<double> p;
  p.normal << -1, 0;
  p.force = 10;
  p.null_damping = 10;
  const sim::Result r = sim::simulate(s.model, wrap(HybridForceControl<double>(s.model, p)), s.task, s.q0,
                                      VectorXd::Zero(3), tight(4.0, 0.01), plant);
  const long e = r.size() - 1;
  std::printf("hybrid on the filtered force: F_n = %.9f N, reading %.9f N\n", -r.contact_force(e, 0),
              -r.measured_force(e, 0));
  CHECK(-r.contact_force(e, 0) == Approx(10).epsilon(1e-6));
  CHECK(-r.measured_force(e, 0) == Approx(10).epsilon(1e-6));
}

TEST_CASE("force sensor: bad input names the field") {
  const Press s;
  const auto field_of = [&](const sim::Plant& plant, const sim::Options& o) {
    try {
      s.run(o, plant);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("none");
  };
  sim::Plant plant = s.plant;
  ForceSensorParams<double> sp;
  sp.noise = 0.1;
  plant.force_sensor = sp;
  CHECK(field_of(plant, tight(0.1, 0.01)) == "noise");  // noise needs a sampled controller
  plant.contact.reset();
  plant.force_sensor->noise = 0;
  CHECK(field_of(plant, tight(0.1, 0.01)) == "force_sensor");  // nothing to measure without a contact
  plant = s.plant;
  plant.force_sensor = ForceSensorParams<double>();
  plant.force_sensor->time_constant = -1;
  CHECK(field_of(plant, tight(0.1, 0.01)) == "time_constant");
}
