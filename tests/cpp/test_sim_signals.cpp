// A controller's signals (its signals() table, catalog.hpp) recorded by a run: SNS's task scale and saturated
// rows at every output sample, row for row those of the controller called at that sample's state again.
#include <catch2/catch.hpp>

#include <memory>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/control/sns.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

/// A 4-R arm along a line whose acceleration the joints' tight acceleration limits cannot follow all the way.
struct Scene {
  Modeld arm = Modeld::uniform(4, 0.5, 1.0, 0.0);
  VectorXd q0 = (VectorXd(4) << 0.6, 0.5, 0.4, 0.3).finished(), zero = VectorXd::Zero(4);
  LineTask<double> task{line(arm, q0)};
  SnsParams<double> params = limits();
  sim::Options options = solver();

  static LineParams<double> line(const Modeld& arm, const VectorXd& q0) {
    Data<double> d(arm);
    LineParams<double> lp;
    lp.x0 = fast_kinematics(arm, d, q0, VectorXd::Zero(4)).x;
    lp.x1 = lp.x0 + Vector2d(-0.6, -0.5);
    lp.T = 1.0;
    return lp;
  }
  static SnsParams<double> limits() {
    SnsParams<double> p;
    p.Kp = 64;
    p.Kv = 16;
    p.null_damping = 2.0;
    p.qdd_max = VectorXd::Constant(4, 1.5);  // [rad/s^2]
    return p;
  }
  static sim::Options solver() {
    sim::Options o;
    o.t_end = 1.5;
    o.dt = 0.01;
    return o;
  }
  sim::Result run(const std::shared_ptr<SnsControl<double>>& c, const sim::Signals& signals) {
    return sim::simulate(
        arm, [c](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& r, VectorXd& tau) {
          c->compute(t, q, qd, r, tau);
        },
        [this](double t, sim::Reference& r) { task(t, r); }, q0, zero, options, {}, signals);
  }
};

}  // namespace

TEST_CASE("a run records SNS's task scale and saturations, those of the controller at each sample's state") {
  Scene s;
  auto c = std::make_shared<SnsControl<double>>(s.arm, s.params);
  const sim::Signals signals = sim::signals_of(std::shared_ptr<const SnsControl<double>>(c));
  REQUIRE(signals.names == std::vector<std::string>{"scale", "saturated"});
  const sim::Result r = s.run(c, signals);
  REQUIRE(r.signal_names == signals.names);
  REQUIRE(r.signals.rows() == r.size());
  REQUIRE(r.signals.cols() == 2);
  CHECK(r.signals.col(0).maxCoeff() == 1.0);
  CHECK(r.signals.col(0).minCoeff() < 0.9);  // the limits matter: the task was scaled down
  CHECK(r.signals.col(0).minCoeff() >= 0.0);
  CHECK(r.signals.col(1).maxCoeff() >= 1.0);
  SnsControl<double> again(s.arm, s.params);  // the law again, at every recorded state
  VectorXd tau(4);
  sim::Reference ref;
  for (long k = 0; k < r.size(); ++k) {
    s.task(r.t(k), ref);
    again.compute(r.t(k), r.q.row(k).transpose(), r.qd.row(k).transpose(), ref, tau);
    INFO("t = " << r.t(k));
    CHECK(r.signals(k, 0) == again.scale());
    CHECK(r.signals(k, 1) == again.saturated());
    CHECK((r.tau.row(k).transpose() - tau).norm() == 0.0);
  }
}

TEST_CASE("no signals: a controller without a table, or a run that records the state alone") {
  Scene s;
  const auto plain = std::make_shared<const PseudoinverseControl<double>>(s.arm);
  const sim::Signals none = sim::signals_of(plain);
  CHECK(none.names.empty());
  CHECK_FALSE(none.read);
  auto c = std::make_shared<SnsControl<double>>(s.arm, s.params);
  const sim::Signals signals = sim::signals_of(std::shared_ptr<const SnsControl<double>>(c));
  CHECK(s.run(c, none).signals.cols() == 0);
  s.options.record_torques = false;
  const sim::Result r = s.run(c, signals);
  CHECK(r.signals.cols() == 0);
  CHECK(r.signal_names.empty());
}
