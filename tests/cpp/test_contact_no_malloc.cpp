// No heap allocation in the contact evaluations, the force sensor and joint_torques once the Contact exists, fixed
// and dynamic N. Two guards (counting_new.hpp): EIGEN_RUNTIME_NO_MALLOC with a throwing eigen_assert, and a counting
// global operator new for everything else.
#include "counting_new.hpp"
#include "scene.hpp"

#include <catch2/catch.hpp>

#include <nrplanar/world/contact.hpp>
#include <nrplanar/world/force_sensor.hpp>
#include <nrplanar/world/joint_torques.hpp>

using namespace nrplanar;

namespace {
template <int N>
void check_calls(int n, bool links) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto model = Model<double, N>::uniform(n, 0.4);
  ContactParams<double> p;
  p.links = links;
  Contact<double, N> contact(model, georef::mixed_world(), p);
  Data<double, N> data(model);
  ForceSensorParams<double> sp;
  sp.time_constant = 0.01;
  sp.noise = 0.1;
  const ForceSensor<double> sensor(sp);
  const Vector q = Vector::LinSpaced(n, 0.2, 0.7), qd = Vector::LinSpaced(n, -0.5, 0.5);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(contact.size(), 1e-5);
  Eigen::VectorXd g(contact.roots());
  Vector grad = Vector::Zero(n), tau = Vector::Zero(n);  // set: GCC 12 cannot see joint_torques writes tau first
  Eigen::Vector2d s(1, 2), sd;
  long count = -1;
  bool threw = false;
  {
    CountingNoMalloc guard;  // no Catch macros inside: they may allocate themselves
    try {
      contact.compute(q, qd, z);
      contact.compute(2.0 * q, qd, z);  // expressions, no temporary
      contact.compute(q, qd, z.head(contact.size()));
      contact.switching(g);
      contact.switching(g.head(contact.roots()));
      for (int i = 0; i < contact.size(); ++i) contact.depth_gradient(i, grad);
      sd = sensor.derivative(contact.tip_force(), s);
      s = sensor.read(contact.tip_force(), s, 17);
      joint_torques(model, data, q, contact.tip_force(), ArmPoint<double>{}, tau);
      joint_torques(model, data, q, Eigen::Vector2d(1, 0), ArmPoint<double>{0, 0.1}, tau);
    } catch (const std::exception&) {
      threw = true;
    }
    count = guard.count();
  }
  INFO("n = " << n << ", links = " << links);
  CHECK(!threw);
  CHECK(count == 0);
}
}  // namespace

TEST_CASE("the guards catch an allocation") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("contact, sensor and joint_torques allocate nothing, fixed N") {
  for (bool links : {false, true}) {
    check_calls<1>(1, links);
    check_calls<4>(4, links);
    check_calls<12>(12, links);
  }
}

TEST_CASE("contact, sensor and joint_torques allocate nothing, dynamic N") {
  for (bool links : {false, true})
    for (int n : {1, 5, 30}) check_calls<Eigen::Dynamic>(n, links);
}
