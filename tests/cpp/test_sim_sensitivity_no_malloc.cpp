// No heap allocation in the differentiated right-hand sides once the loop is built: CVODES calls the sensitivity
// right-hand side and the Jacobian at every step, each an AutoDiff pass through model, controller and task.
#include "no_malloc.hpp"

#include <catch2/catch.hpp>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/criteria/manipulability.hpp>
#include <nrplanar/sim/adjoint.hpp>
#include <nrplanar/sim/sensitivity.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
// A 5-R arm under control (16) on a line, as example 1.
struct Scene {
  static PseudoinverseControl<double>::Params control() {
    PseudoinverseControl<double>::Params cp;
    cp.null_damping = 2;
    return cp;
  }
  static LineTask<double>::Params line() {
    LineTask<double>::Params lp;
    lp.x0 = Eigen::Vector2d(0.5, 1.0);
    lp.x1 = Eigen::Vector2d(0.75, 0.55);
    return lp;
  }
  const Modeld model = Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  const sim::ControllerBlueprint cb = sim::controller_blueprint<PseudoinverseControl<double>>(model, control());
  const sim::TaskBlueprint tb = sim::task_blueprint<LineTask<double>>(line());
  const sim::ControllerFunction c = cb.make();
  const sim::TaskFunction task = tb.make();
  const sim::Plant plant;
  const sim::Options options;
};
}  // namespace

TEST_CASE_METHOD(Scene, "the right-hand sides, the exact Jacobian and the samples' passes allocate nothing") {
  // 20 parameters: three passes of 8 directions
  const auto ps = sim::resolve_parameters({"Kp", "Kv", "x1", "m", "I", "g0", "q0"}, model, cb, tb);
  sim::detail::DifferentiatedLoop loop(model, c, task, plant, options, cb, tb, ps, true);
  const int p = loop.sensitivity_count();
  REQUIRE(p == 20);
  VectorXd y(10), ydot(10);
  y << 1.4, -0.5, -0.6, -0.5, -0.4, 0.3, -0.2, 0.5, 0.1, -0.4;
  MatrixXd S = MatrixXd::Constant(10, p, 0.1), Sdot(10, p), J(10, 10);
  VectorXd Y(10 * (1 + p)), Ydot(10 * (1 + p));
  Y << y, Eigen::Map<const VectorXd>(S.data(), 10 * p);
  sim::Options states_only = options;  // the samples' pass of the task alone
  states_only.record_torques = false;
  sim::detail::DifferentiatedLoop task_only(model, c, task, plant, states_only, cb, tb, ps, false);
  sim::Result r, rs;
  r.tau_sensitivity.resize(1, loop.tau_sensitivity_columns());
  r.error_sensitivity.resize(1, loop.error_sensitivity_columns());
  rs.error_sensitivity.resize(1, task_only.error_sensitivity_columns());
  REQUIRE(task_only.tau_sensitivity_columns() == 0);
  {
    NoMalloc guard;
    loop.rhs(0.7, y.data(), ydot.data());
    loop.sensitivity_rhs(0.7, y.data(), S.data(), Sdot.data());
    loop.jacobian(0.7, y.data(), J.data());
    loop.augmented_rhs(0.8, Y.data(), Ydot.data());
    loop.record_sensitivity(0.8, Y.data(), Y.data() + 10, r, 0);
    task_only.record_sensitivity(0.8, Y.data(), Y.data() + 10, rs, 0);
  }
  CHECK(Ydot.allFinite());
  CHECK(r.tau_sensitivity.allFinite());
  CHECK(rs.error_sensitivity == r.error_sensitivity);
  CHECK(Sdot.allFinite());
  CHECK(J.allFinite());
  // sdot_j = J s_j + df/dp_j: for the initial state's entries (no df/dp) exactly the Jacobian's product
  for (int j = 15; j < 20; ++j) CHECK((Sdot.col(j) - J * S.col(j)).norm() <= 1e-12 * (1 + Sdot.col(j).norm()));
}

TEST_CASE_METHOD(Scene, "the adjoint right-hand side, quadrature and Newton matrix allocate nothing") {
  sim::Cost cost;
  cost.tracking = 1e6;
  cost.effort = 1e-4;
  cost.energy = 1e-2;
  cost.criterion = -1.0;  // the criterion on Dual, on each pass's seeded arm
  cost.w = sim::criterion_blueprint<Manipulability<double>>(model, {});
  // 10 state directions and 21 parameters: passes with y, with the controller's and the task's parameters, and
  // passes of the arm's parameters alone (which skip the controller)
  const auto ps = sim::resolve_parameters({"Kp", "x1", "m", "I", "L", "g0", "q0"}, model, cb, tb);
  sim::detail::AdjointLoop loop(model, c, task, plant, options, cb, tb, ps, cost);
  sim::detail::DifferentiatedLoop reference(model, c, task, plant, options, cb, tb, {}, true);
  VectorXd y(10), lambda(10), rate(10), quadrature(loop.adjoint_quadratures());
  y << 1.4, -0.5, -0.6, -0.5, -0.4, 0.3, -0.2, 0.5, 0.1, -0.4;
  lambda << 0.2, -0.1, 0.4, 0.3, -0.5, 0.1, 0.05, -0.2, 0.3, 0.15;
  MatrixXd JB(10, 10), J(10, 10);
  loop.adjoint_rhs(0.6, y.data(), lambda.data(), rate.data());  // the first call sizes the cache
  y(2) += 0.01;
  {
    NoMalloc guard;
    loop.adjoint_rhs(0.7, y.data(), lambda.data(), rate.data());
    loop.adjoint_quadrature(0.7, y.data(), lambda.data(), quadrature.data());
    loop.adjoint_jacobian(0.7, y.data(), JB.data());
  }
  CHECK(rate.allFinite());
  CHECK(quadrature.allFinite());
  // the Newton matrix of the backward run is -f_y^T, f_y as the forward run's exact Jacobian gives it
  reference.jacobian(0.7, y.data(), J.data());
  CHECK((JB + J.transpose()).norm() <= 1e-12 * J.norm());
  // q0's entries (the last 5 gradient entries before the terms) do not enter f or l: their rates are 0
  CHECK(quadrature.segment(loop.count() - 5, 5).norm() == 0.0);
}
