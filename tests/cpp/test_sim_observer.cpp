// The simulator's observer: called after every output sample with the result so far; false stops the run.
#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>

using namespace nrplanar;

namespace {
// tau = 0: the arm falls under gravity, damped by friction
const sim::ControllerFunction passive = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                                           const sim::Reference&, Eigen::VectorXd& tau) { tau.setZero(); };
}  // namespace

TEST_CASE("the observer sees every output sample, in order, with the rows filled so far") {
  const auto arm = Modeld::uniform(3, 0.5, 1.0, 0.2);
  sim::Options o;
  o.t_end = 0.5;
  o.dt = 0.1;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> qs;
  long last_steps = 0;
  o.observer = [&](const sim::Result& r, long rows) {
    times.push_back(r.t(rows - 1));
    qs.push_back(r.q.row(rows - 1).transpose());
    CHECK(r.stats.steps >= last_steps);
    last_steps = r.stats.steps;
    return true;
  };
  const sim::Result r = sim::simulate(arm, passive, {}, Eigen::VectorXd::Constant(3, 0.3), Eigen::VectorXd::Zero(3), o);
  REQUIRE(static_cast<long>(times.size()) == r.size());
  for (long k = 0; k < r.size(); ++k) {
    CHECK(times[k] == r.t(k));
    CHECK(qs[k] == r.q.row(k).transpose());
  }
  CHECK(last_steps == r.stats.steps);
}

TEST_CASE("an observer that returns false stops the run; the partial result equals the start of a full run") {
  const auto arm = Modeld::uniform(3, 0.5, 1.0, 0.2);
  sim::Options o;
  o.t_end = 1.0;
  o.dt = 0.1;
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(3, 0.3), qd0 = Eigen::VectorXd::Zero(3);
  const sim::Result full = sim::simulate(arm, passive, {}, q0, qd0, o);
  o.observer = [](const sim::Result& r, long rows) { return r.t(rows - 1) < 0.35; };
  try {
    sim::simulate(arm, passive, {}, q0, qd0, o);
    FAIL("the run was not stopped");
  } catch (const sim::SimulationError& e) {
    CHECK_THAT(e.what(), Catch::Contains("stopped by the observer"));
    CHECK(e.flag() == 0);
    const sim::Result& p = e.partial_result();
    REQUIRE(p.size() == 5);  // t = 0, 0.1, 0.2, 0.3, 0.4
    CHECK(p.t(4) == Approx(0.4));
    CHECK(p.q == full.q.topRows(5));
  }
}
