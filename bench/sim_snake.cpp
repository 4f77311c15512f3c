// Issue 17: O(n) closed loops for hyper-redundant arms. A snake of n = 10 ... 1000 links (2 m, 10 kg in all, on a
// horizontal plane) whose tip follows a circle for 10 s under the paper's control (16) with null-space damping,
// simulated by sim::simulate: CPU time per simulated second, CVODE's counters, the tracking error once the start's
// transient has settled, and the growth exponent of the time with n.
//
//   sim_snake [--accuracy] [Google Benchmark flags]
//
// --accuracy runs the 1000-link snake at the bench's tolerances and at 1000 times tighter ones and prints how far
// apart the two tips and joint angles come over the 10 s, then exits.
//
// Every step of the loop is O(n): control (16) is fast_kinematics, a 2 x 2 inverse and rnea (no H), the plant is
// aba, the solver is Adams with fixed-point iteration (no Jacobian), and the controller, the plant and the output
// kinematics use a linear Data (Storage::linear: no n x n matrix). The tolerances are rtol 1e-6, atol 1e-8 rather
// than the library's 1e-8, 1e-10: the torques' round trip through the dynamics (rnea, then aba) loses digits as the
// joint-space inertia's condition number grows (at n = 1000 the commanded and the simulated accelerations differ by
// 1e-4 of the largest), and an error test tighter than that noise makes the step size follow the noise.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/circle.hpp>

#include "bench_common.hpp"

namespace {

using Eigen::VectorXd;

/// The snake of n links and its circle: an arc turning 3 rad, the tip's circle of radius 0.1 m at 2 rad/s starting
/// at the tip, Kp = 100 1/s^2, Kv = 20 1/s (critically damped task error), self-motion damping 2 1/s.
struct Snake {
  explicit Snake(int n, double rtol = 1e-6, double atol = 1e-8)
      : model(nrplanar::Modeld::uniform(n, 2.0 / n, 10.0 / n, 0.01, 0.0, 0.0)),
        q0(arc(n)),
        qd0(VectorXd::Zero(n)),
        task(circle(model, q0)),
        control(model, gains()) {
    options.t_end = 10.0;
    options.dt = 0.01;
    options.rtol = rtol;
    options.atol = atol;
    options.record_torques = false;  // the state, the tip and the reference at 1001 samples
  }

  /// The start: the first link along x, each further joint turned by 3/n rad, an arc of 3 rad in all.
  static VectorXd arc(int n) {
    VectorXd q = VectorXd::Constant(n, 3.0 / n);
    q(0) = 0.0;
    return q;
  }
  static nrplanar::CircleParams<double> circle(const nrplanar::Modeld& model, const VectorXd& q0) {
    nrplanar::Data<double> data(model, nrplanar::Storage::linear);
    nrplanar::CircleParams<double> c;
    c.radius = 0.1;
    c.center = nrplanar::fast_kinematics(model, data, q0, VectorXd::Zero(model.n())).x - Eigen::Vector2d(0.1, 0.0);
    c.omega = 2.0;
    return c;
  }
  static nrplanar::PseudoinverseParams<double> gains() {
    nrplanar::PseudoinverseParams<double> p;
    p.Kp = 100.0;
    p.Kv = 20.0;
    p.null_damping = 2.0;
    return p;
  }

  nrplanar::sim::Result run() {
    return nrplanar::sim::simulate(
        model,
        [this](double t, const VectorXd& q, const VectorXd& qd, const nrplanar::sim::Reference& ref, VectorXd& tau) {
          control.compute(t, q, qd, ref, tau);
        },
        [this](double t, nrplanar::sim::Reference& ref) { task(t, ref); }, q0, qd0, options);
  }

  nrplanar::Modeld model;
  VectorXd q0, qd0;
  nrplanar::CircleTask<double> task;
  nrplanar::PseudoinverseControl<double> control;
  nrplanar::sim::Options options;
};

/// The largest |x_ref - x| [m] from t = 2 s on, when the start's transient (the tip at rest, the circle moving at
/// 0.2 m/s) has died out.
double settled_error(const nrplanar::sim::Result& r) {
  double e = 0.0;
  for (long k = 0; k < r.size(); ++k)
    if (r.t(k) >= 2.0) e = std::max(e, r.error.row(k).norm());
  return e;
}

void BM_snake_circle_10s(benchmark::State& state) {
  Snake s(static_cast<int>(state.range(0)));
  nrplanar::sim::Result r;
  for (auto _ : state) {
    r = s.run();
    benchmark::DoNotOptimize(r.q.data());
  }
  if (r.t(r.size() - 1) != 10.0) state.SkipWithError("the run stopped before 10 s");
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["err_um"] = 1e6 * settled_error(r);
  state.counters["time_per_rhs"] =
      benchmark::Counter(static_cast<double>(r.stats.rhs_evals),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_snake_circle_10s)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

/// The console's table, then the CPU time per simulated second for each n and the growth exponent between them.
class GrowthReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs)
      if (!run.error_occurred && run.run_type == Run::RT_Iteration)
        seconds_[std::stol(run.run_name.args)] = run.GetAdjustedCPUTime() * 1e-3;  // ms (Unit) -> s
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nn      CPU per simulated second [ms]   growth exponent from the previous n\n");
    const std::pair<const long, double>* prev = nullptr;
    for (const auto& entry : seconds_) {
      std::printf("%-6ld %31.3g", entry.first, 1e3 * entry.second / 10.0);
      if (prev)
        std::printf("   %35.2f", std::log(entry.second / prev->second) / std::log(double(entry.first) / prev->first));
      std::printf("\n");
      prev = &entry;
    }
    std::vector<double> n, t;
    for (const auto& entry : seconds_) n.push_back(double(entry.first)), t.push_back(entry.second);
    if (seconds_.count(1000))
      std::printf("growth exponent from n = 100 to 1000 (least squares): %.2f (target <= 1.1); 1000 links, 10 s: "
                  "%.3f s CPU (target < 2 s)\n",
                  bench::loglog_slope(n, t, 100), seconds_[1000]);
  }

 private:
  std::map<long, double> seconds_;  // n -> CPU seconds of the 10 s run
};

int accuracy() {
  Snake loose(1000), tight(1000, 1e-9, 1e-11);
  const nrplanar::sim::Result a = loose.run(), b = tight.run();
  const double tip = (a.x - b.x).rowwise().norm().maxCoeff();
  const double joints = (a.q - b.q).cwiseAbs().maxCoeff();
  std::printf("1000 links, 10 s: rtol 1e-6, atol 1e-8 (%ld steps) against rtol 1e-9, atol 1e-11 (%ld steps):\n"
              "  tips at most %.3g m apart, joint angles at most %.3g rad; settled tracking error %.3g m and %.3g m\n",
              a.stats.steps, b.stats.steps, tip, joints, settled_error(a), settled_error(b));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--accuracy") return accuracy();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  GrowthReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
