// Task-priority control (both projections, with the clearance and secondary levels active), SNS (every limit set,
// rows saturated) and the clearance criterion allocate nothing at call time. Dynamic N only: the case where an
// allocation could hide (fixed N never touches the heap).
#include "no_malloc.hpp"

#include <catch2/catch.hpp>

#include <nrplanar/control/sns.hpp>
#include <nrplanar/control/task_priority.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/nrplanar.hpp>

using namespace nrplanar;
using Eigen::Vector2d;
using Eigen::VectorXd;

TEST_CASE("task priority, SNS and the clearance criterion allocate nothing at call time") {
  const Modeld model = Modeld::uniform(7, 0.3, 1.0, 0.1);
  const VectorXd q = VectorXd::Constant(7, 0.25), qd = VectorXd::Constant(7, 0.3);
  Data<double> d(model);
  kinmodel(model, d, q, qd);
  TaskReference<double> ref;
  ref.x = d.x + Vector2d(0.05, -0.02);
  World<double> world;
  world.add(Circle<double>{Vector2d(0.6, 0.6), 0.1});
  world.add(Polygon<double>{(Eigen::Matrix<double, 2, 3>() << 1.0, 1.4, 1.2, 0.0, 0.1, 0.5).finished()});
  VectorXd tau(7), grad(7);

  ObstacleClearanceParams<double> cp;
  cp.obstacles = world;
  cp.activation = 2.0;
  ObstacleClearance<double> crit(model, cp);

  TaskPriorityParams<double> tp;
  tp.obstacles = world;
  tp.activation = 2.0;  // the clearance level is on
  tp.secondary = [](double, TaskReference<double>& r) {  // an elbow point
    r.link = 2;
    r.along = 0.1;
    r.x = Vector2d(0.5, 0.5);
    r.xd.setZero();
    r.xdd.setZero();
  };
  tp.posture = VectorXd::Zero(7);
  tp.posture_Kp = 2;
  tp.null_damping = 1;
  tp.criterion = gradient_of(crit);
  tp.criterion_gain = 1;
  TaskPriorityControl<double> orth(model, tp);
  tp.projection = TaskPriorityParams<double>::Projection::dynamically_consistent;
  TaskPriorityControl<double> dc(model, tp);

  SnsParams<double> sp;
  sp.q_min = VectorXd::Constant(7, -0.3);
  sp.q_max = VectorXd::Constant(7, 0.3);
  sp.qd_max = VectorXd::Constant(7, 0.5);
  sp.qdd_max = VectorXd::Constant(7, 5.0);
  sp.tau_max = VectorXd::Constant(7, 50.0);
  sp.null_damping = 1;
  SnsControl<double> sns(model, sp);

  NoMalloc guard;
  orth.compute(0.0, q, qd, ref, tau);
  CHECK(orth.levels() == 3);
  dc.compute(0.0, q, qd, ref, tau);
  CHECK(dc.levels() == 3);
  sns.compute(0.0, q, qd, ref, tau);
  CHECK(sns.saturated() > 0);
  crit.gradient(q, grad);
  CHECK(std::isfinite(crit.value(q)));
}
