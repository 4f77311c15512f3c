// Issue 12's cost of the world from C++: the 7-R arm of examples/obstacles7r.py along its 1 m line past two circles,
// 10 s simulated (1001 samples), under each controller that keeps it clear, beside the plain run of the same arm
// and task in empty space (control (16) with self-motion damping, no obstacles in the plant). Each benchmark also
// reports the runs' mean steps and right-hand sides and the minimum clearance; compare the CPU times with the plain
// run's. Each measurement is kStarts runs from starts 1e-13 rad apart (see kStarts).
//
//   sim_obstacles [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <memory>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/control/sns.hpp>
#include <nrplanar/control/task_priority.hpp>
#include <nrplanar/criteria/obstacle_clearance.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

namespace {

using Eigen::VectorXd;
using nrplanar::sim::Reference;

constexpr int n = 7;
constexpr double activation = 0.15;  // [m] the clearance below which the avoidance acts

/// The scene of examples/obstacles7r.py (python/nrplanar/runs/obstacles7r.toml).
struct Scene {
  nrplanar::Modeld model = nrplanar::Modeld::uniform(n, 0.3, 1.0, 0.1);  // slender links, B = 0.1 N m s/rad
  VectorXd q0 = (VectorXd(n) << 1.3, -0.35, -0.35, -0.35, -0.35, -0.35, -0.35).finished();
  nrplanar::World<double> world = obstacles();
  nrplanar::LineTask<double> task{line()};
  VectorXd q_min = (VectorXd(n) << 1.0, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2).finished();
  VectorXd q_max = (VectorXd(n) << 1.7, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2).finished();

  static nrplanar::World<double> obstacles() {
    nrplanar::World<double> w;
    nrplanar::Circle<double> c;
    c.center << 0.45, 0.99;
    c.radius = 0.08;
    w.add(c);
    c.center << 0.05, 0.58;
    c.radius = 0.07;
    w.add(c);
    return w;
  }
  nrplanar::LineParams<double> line() const {
    nrplanar::Data<double> data(model);
    nrplanar::LineParams<double> p;
    p.x0 = nrplanar::fast_kinematics(model, data, q0, VectorXd::Zero(n)).x;
    p.x1 = p.x0 + Eigen::Vector2d(-1.0, 0.0);
    p.T = 2.0;
    p.t0 = 0.25;
    return p;
  }
  /// The null-space gradient of the clearance criterion, for the null-space controllers.
  nrplanar::NullSpace<double>::Gradient clearance_gradient() const {
    nrplanar::ObstacleClearanceParams<double> p;
    p.obstacles = world;
    p.activation = activation;
    auto c = std::make_shared<nrplanar::ObstacleClearance<double>>(model, p);
    return [c](const VectorXd& q, VectorXd& grad) { c->gradient(q, grad); };
  }

  template <typename Control>
  nrplanar::sim::Result run(Control& control, const nrplanar::sim::Plant& plant) const {
    nrplanar::sim::Options o;
    o.t_end = 10.0;
    o.dt = 0.01;
    return nrplanar::sim::simulate(
        model,
        [&control](double t, const VectorXd& q, const VectorXd& qd, const Reference& ref, VectorXd& tau) {
          control.compute(t, q, qd, ref, tau);
        },
        [this](double t, Reference& ref) { task(t, ref); }, q0, VectorXd::Zero(n), o, plant);
  }
  /// The obstacles, and with `limits` the plant's joint stops 0.05 rad beyond the controller's limits, as an arm's
  /// mechanical stops lie beyond its software limits. SNS brings a joint to its limit and holds it there: stops
  /// placed exactly at the limits are grazed at the level of rounding during the 7.75 s at rest (up to 2815
  /// contact and release events in one run, each a restart of the solver), which examples/obstacles7r.py, 3 s
  /// long, never reaches.
  nrplanar::sim::Plant with_world(bool limits) const {
    nrplanar::sim::Plant p;
    p.world = world;
    if (limits) {
      p.limits.q_min = q_min.array() - 0.05;
      p.limits.q_max = q_max.array() + 0.05;
    }
    return p;
  }
};

/// The starts of one measurement: q0, and q0 with q_1 moved by k 1e-13 rad. Adams' step sequence on this loop is
/// chaotic in the last bits (the plain run takes 378 to 577 steps over these starts, the controllers' switching
/// adds more), so one start's time is a draw; the sum over the starts compares like with like.
constexpr int kStarts = 8;

template <typename Make>
void timed(benchmark::State& state, Make make, bool obstacles, bool limits) {
  Scene s;
  const nrplanar::sim::Plant plant = obstacles ? s.with_world(limits) : nrplanar::sim::Plant{};
  const VectorXd q0 = s.q0;
  double steps = 0, rhs = 0, clearance = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    steps = rhs = 0;
    for (int k = 0; k < kStarts; ++k) {
      s.q0 = q0;
      s.q0(0) += k * 1e-13;
      auto control = make(s);  // a fresh controller per run, as a run from Python gets
      const nrplanar::sim::Result r = s.run(control, plant);
      benchmark::DoNotOptimize(r.q.data());
      steps += static_cast<double>(r.stats.steps);
      rhs += static_cast<double>(r.stats.rhs_evals);
      if (r.clearance.size()) clearance = std::min(clearance, r.clearance.minCoeff());
    }
  }
  state.counters["steps"] = steps / kStarts;  // per run
  state.counters["rhs"] = rhs / kStarts;
  if (std::isfinite(clearance)) state.counters["min_clearance_mm"] = 1e3 * clearance;
}

/// Params of any of the controllers with the example's gains: Kp = 400 1/s^2, Kv = 40 1/s, self-motion damping 2 1/s.
template <typename Params>
Params gains() {
  Params p;
  p.Kp = 400.0;
  p.Kv = 40.0;
  p.null_damping = 2.0;
  return p;
}

void BM_plain_no_obstacles(benchmark::State& state) {
  timed(state, [](const Scene& s) {
    return nrplanar::PseudoinverseControl<double>(s.model, gains<nrplanar::PseudoinverseParams<double>>());
  }, false, false);
}
void BM_clearance_criterion(benchmark::State& state) {
  timed(state, [](const Scene& s) {
    auto p = gains<nrplanar::PseudoinverseParams<double>>();
    p.criterion = s.clearance_gradient();
    p.criterion_gain = 400.0;
    return nrplanar::PseudoinverseControl<double>(s.model, p);
  }, true, false);
}
void BM_task_priority(benchmark::State& state) {
  timed(state, [](const Scene& s) {
    auto p = gains<nrplanar::TaskPriorityParams<double>>();
    p.obstacles = s.world;
    p.activation = activation;
    return nrplanar::TaskPriorityControl<double>(s.model, p);
  }, true, false);
}
void BM_sns_joint_limits(benchmark::State& state) {
  timed(state, [](const Scene& s) {
    auto p = gains<nrplanar::SnsParams<double>>();
    p.criterion = s.clearance_gradient();
    p.criterion_gain = 400.0;
    p.q_min = s.q_min;
    p.q_max = s.q_max;
    p.qd_max = VectorXd::Constant(n, 3.0);
    return nrplanar::SnsControl<double>(s.model, p);
  }, true, true);
}

BENCHMARK(BM_plain_no_obstacles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_clearance_criterion)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_task_priority)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sns_joint_limits)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
