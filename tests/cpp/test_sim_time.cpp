// The simulator's time axis: output times far from the origin, intervals the axis cannot resolve, too many samples,
// the trajectory independent of the output times, and a run stopped by its interrupt.
#include <catch2/catch.hpp>

#include <cmath>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>

using namespace nrplanar;
using Eigen::VectorXd;

namespace {
const sim::ControllerFunction passive = [](double, const VectorXd&, const VectorXd&, const sim::Reference&,
                                           VectorXd& tau) { tau.setZero(); };
const Modeld arm = Modeld::uniform(3, 0.6, 1.0, 0.3);
const VectorXd q0 = VectorXd::Constant(3, 0.4), z = VectorXd::Zero(3);

sim::Options span(double t0, double t_end, double dt) {
  sim::Options o;
  o.t0 = t0;
  o.t_end = t_end;
  o.dt = dt;
  return o;
}
}  // namespace

TEST_CASE("a start far from the origin: every output time distinct, the motion that of a start at 0") {
  for (const double t0 : {1.7e9, -3.0e8, 4.5e10}) {
    const sim::Result far = sim::simulate(arm, passive, {}, q0, z, span(t0, t0 + 1.0, 1e-3));
    const sim::Result near = sim::simulate(arm, passive, {}, q0, z, span(0.0, 1.0, 1e-3));
    REQUIRE(far.size() == near.size());
    for (long k = 1; k < far.size(); ++k) {
      CHECK(far.t(k) > far.t(k - 1));
      CHECK(far.q.row(k) != far.q.row(k - 1));  // no row repeats the one before under the next time stamp
    }
    // a passive arm is time-invariant: the same motion, up to the rounding of the times (spacing / dt)
    const double spacing = std::nextafter(std::abs(t0) + 1, INFINITY) - (std::abs(t0) + 1);
    CHECK((far.q - near.q).cwiseAbs().maxCoeff() <= 1e-6 + 1e3 * spacing);
  }
}

TEST_CASE("intervals the time axis cannot resolve, and runs of too many samples, are refused by name") {
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, span(1e12, 1e12 + 1, 1e-3)),
                    Catch::Contains("dt: 0.001 s cannot be resolved at t = 1e+12 s"));
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, span(0.0, 1.0, 1e-300)),
                    Catch::Contains("dt: 1e-300 s cannot be resolved"));
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, span(0.0, 1.0, 1e-9)),
                    Catch::Contains("more than 1e+08"));
  sim::Options o = span(0.0, 0.2, 0.01);
  o.control_period = 1e-300;
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, o), Catch::Contains("control_period: 1e-300 s cannot be"));
  o.control_period = 1e-9;  // 2e8 ticks
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, o), Catch::Contains("control_period: 1e-09 s over 0.2 s"));
  o = span(0.0, 1.0, 0.1);
  o.atol = 1e-300;
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, o), Catch::Contains("atol: must be >= 1e-30"));
  o = span(0.0, 1.0, 0.1);
  o.output_times = {0.0, 0.5, 0.5 + 1e-17};
  CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, q0, z, o), Catch::Contains("output_times[2]"));
}

TEST_CASE("the trajectory does not depend on the output times") {
  const sim::Result coarse = sim::simulate(arm, passive, {}, q0, z, span(0.0, 2.0, 0.1));
  const sim::Result fine = sim::simulate(arm, passive, {}, q0, z, span(0.0, 2.0, 0.001));
  REQUIRE(coarse.size() == 21);
  for (long k = 0; k < coarse.size(); ++k) {
    const long j = 100 * k;
    CHECK(fine.t(j) == Approx(coarse.t(k)).margin(1e-12));
    CHECK((fine.q.row(j) - coarse.q.row(k)).cwiseAbs().maxCoeff() <= 1e-14);  // the same steps, interpolated
  }
  CHECK(fine.stats.steps == coarse.stats.steps);
}

TEST_CASE("an interrupt stops a long run with its partial result") {
  sim::Options o = span(0.0, 1e5, 0.01);
  int asked = 0;
  o.interrupt = [&] { return ++asked > 3; };
  o.interrupt_interval = 0.0;
  try {
    sim::simulate(arm, passive, {}, q0, z, o);
    FAIL("not interrupted");
  } catch (const sim::SimulationError& e) {
    CHECK(e.interrupted());
    CHECK_THAT(e.what(), Catch::Contains("interrupted"));
    CHECK(e.partial_result().size() >= 1);
    CHECK(e.time() < 1e5);
  }
}
