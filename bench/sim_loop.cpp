// The closed loop from C++ (issue 18): the paper's example 1 (line5r: a 5-R arm along a straight line under the
// pseudoinverse control (16)) simulated for 10 s by sim::simulate, with 1001 output samples (dt = 0.01), and the
// pieces of its cost timed alone: one right-hand side (task, controller, forward dynamics), the same run recording
// the state alone, and a run with two output samples (what the 999 others cost is the difference).
//
//   sim_loop [--trajectory=FILE] [--once=K] [Google Benchmark flags]
//
// --trajectory=FILE writes t, q, qd of the 10 s run (%.17g, one row per output sample) and the solver's counters
// and exits: bench/sim_compare.py checks the other routes against it before timing them beside this one.
// --once=K runs the 10 s simulation K times and exits (for profilers: callgrind, perf).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_common.hpp"
#include "example1.hpp"

namespace {

using Eigen::VectorXd;
using nrplanar::sim::Reference;

/// The run of python/nrplanar/runs/line5r.toml (examples/example1.hpp), for t_end = 10 s and dt = 0.01 s.
struct Line5r : example1::Setup {
  nrplanar::LineTask<double> task{line};
  nrplanar::PseudoinverseControl<double> control{model, gains};
  nrplanar::sim::Options options = solver();

  static nrplanar::sim::Options solver() {
    nrplanar::sim::Options o;
    o.t_end = 10.0;
    o.dt = 0.01;  // rtol 1e-8 and atol 1e-10: the defaults, and the run file's
    return o;
  }

  nrplanar::sim::ControllerFunction controller() {
    return [this](double t, const VectorXd& q, const VectorXd& qd, const Reference& ref, VectorXd& tau) {
      control.compute(t, q, qd, ref, tau);
    };
  }
  nrplanar::sim::TaskFunction reference() {
    return [this](double t, Reference& ref) { task(t, ref); };
  }
  nrplanar::sim::Result run() { return nrplanar::sim::simulate(model, controller(), reference(), q0, qd0, options); }
};

void add_counters(benchmark::State& state, const nrplanar::sim::Result& r) {
  state.counters["rhs"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["samples"] = static_cast<double>(r.size());
  // time per right-hand side: the run's time divided by its right-hand sides (kIsIterationInvariantRate inverted)
  state.counters["ns_per_rhs"] =
      benchmark::Counter(static_cast<double>(r.stats.rhs_evals), benchmark::Counter::kIsIterationInvariantRate |
                                                                     benchmark::Counter::kInvert);
}

/// The whole 10 s run: 1001 output samples.
void BM_line5r_10s(benchmark::State& state) {
  Line5r s;
  nrplanar::sim::Result r;
  for (auto _ : state) {
    r = s.run();
    benchmark::DoNotOptimize(r.q.data());
  }
  add_counters(state, r);
}

/// The same integration with two output samples (t0 and t_end): what the 1001 samples cost is the difference.
void BM_line5r_10s_two_samples(benchmark::State& state) {
  Line5r s;
  s.options.output_times = {0.0, 10.0};
  nrplanar::sim::Result r;
  for (auto _ : state) {
    r = s.run();
    benchmark::DoNotOptimize(r.q.data());
  }
  add_counters(state, r);
}

/// The same 1001 samples of the state, tip and reference alone (Options::record_torques = false): no controller
/// or forward dynamics at the samples.
void BM_line5r_10s_states(benchmark::State& state) {
  Line5r s;
  s.options.record_torques = false;
  nrplanar::sim::Result r;
  for (auto _ : state) {
    r = s.run();
    benchmark::DoNotOptimize(r.q.data());
  }
  add_counters(state, r);
}

/// One right-hand side's model work as the simulator does it: the task, the controller (through std::function),
/// the forward dynamics (aba), at the states of the run.
void BM_line5r_rhs(benchmark::State& state) {
  Line5r s;
  const nrplanar::sim::Result r = s.run();
  const auto controller = s.controller();
  const auto reference = s.reference();
  nrplanar::sim::ForwardDynamics fd(s.model);
  VectorXd q(5), qd(5), tau(5), qdd(5);
  Reference ref;
  long k = 0;
  for (auto _ : state) {
    q = r.q.row(k).transpose();
    qd = r.qd.row(k).transpose();
    reference(r.t(k), ref);
    controller(r.t(k), q, qd, ref, tau);
    fd(q, qd, tau, qdd);
    benchmark::DoNotOptimize(qdd.data());
    k = (k + 1) % r.size();
  }
}

BENCHMARK(BM_line5r_10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_line5r_10s_states)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_line5r_10s_two_samples)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_line5r_rhs)->Unit(benchmark::kNanosecond);

int write_trajectory(const std::string& path) {
  Line5r s;
  const nrplanar::sim::Result r = s.run();
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "sim_loop: cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(f, "# steps %ld rhs_evals %ld\n", r.stats.steps, r.stats.rhs_evals);
  for (long k = 0; k < r.size(); ++k) {
    std::fprintf(f, "%.17g", r.t(k));
    for (long i = 0; i < 5; ++i) std::fprintf(f, " %.17g", r.q(k, i));
    for (long i = 0; i < 5; ++i) std::fprintf(f, " %.17g", r.qd(k, i));
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string trajectory = bench::take_flag(&argc, argv, "trajectory");
  const std::string once = bench::take_flag(&argc, argv, "once");
  if (!trajectory.empty()) return write_trajectory(trajectory);
  if (!once.empty()) {
    Line5r s;
    double sum = 0;
    for (long k = std::atol(once.c_str()); k > 0; --k) sum += s.run().q(1000, 0);
    std::printf("%.17g\n", sum);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
