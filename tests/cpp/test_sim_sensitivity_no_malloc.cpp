// No heap allocation in the differentiated right-hand sides once the loop is built: CVODES calls the sensitivity
// right-hand side and the Jacobian at every step, each an AutoDiff pass through model, controller and task.
#include "no_malloc.hpp"

#include <catch2/catch.hpp>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/sim/sensitivity.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST_CASE("the sensitivity right-hand side and the exact Jacobian allocate nothing") {
  const Modeld model = Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  PseudoinverseControl<double>::Params cp;
  cp.null_damping = 2;
  LineTask<double>::Params lp;
  lp.x0 = Eigen::Vector2d(0.5, 1.0);
  lp.x1 = Eigen::Vector2d(0.75, 0.55);
  const sim::ControllerBlueprint cb = sim::controller_blueprint<PseudoinverseControl<double>>(model, cp);
  const sim::TaskBlueprint tb = sim::task_blueprint<LineTask<double>>(lp);
  const sim::ControllerFunction c = cb.make();
  const sim::TaskFunction task = tb.make();
  const sim::Plant plant;
  const sim::Options options;
  // 20 parameters: three passes of 8 directions
  const auto ps = sim::resolve_parameters({"Kp", "Kv", "x1", "m", "I", "g0", "q0"}, model, cb, tb);
  sim::detail::DifferentiatedLoop loop(model, c, task, plant, options, cb, tb, ps, true);
  const int p = loop.sensitivity_count();
  REQUIRE(p == 20);
  VectorXd y(10), ydot(10);
  y << 1.4, -0.5, -0.6, -0.5, -0.4, 0.3, -0.2, 0.5, 0.1, -0.4;
  MatrixXd S = MatrixXd::Constant(10, p, 0.1), Sdot(10, p), J(10, 10);
  std::vector<const double*> in(p);
  std::vector<double*> out(p);
  for (int j = 0; j < p; ++j) {
    in[j] = S.col(j).data();
    out[j] = Sdot.col(j).data();
  }
  {
    NoMalloc guard;
    loop.rhs(0.7, y.data(), ydot.data());
    loop.sensitivity_rhs(0.7, y.data(), in.data(), out.data());
    loop.jacobian(0.7, y.data(), J.data());
  }
  CHECK(Sdot.allFinite());
  CHECK(J.allFinite());
  // sdot_j = J s_j + df/dp_j: for the initial state's entries (no df/dp) exactly the Jacobian's product
  for (int j = 15; j < 20; ++j) CHECK((Sdot.col(j) - J * S.col(j)).norm() <= 1e-12 * (1 + Sdot.col(j).norm()));
}
