// Model construction: factories, casts and the validation of every parameter.
#include <catch2/catch.hpp>
#include <limits>

#include <nrplanar/nrplanar.hpp>

using nrplanar::Modeld;
using Catch::Contains;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd v3(double a, double b, double c) { return Eigen::Vector3d(a, b, c); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("uniform() builds slender rods") {
  const auto m = Modeld::uniform(4, 0.5, 2.0, 0.1, 0.3, 3.7);
  REQUIRE(m.n() == 4);
  CHECK(m.L()(2) == 0.5);
  CHECK(m.Lc()(2) == 0.25);
  CHECK(m.I()(3) == Approx(2.0 * 0.25 / 12).epsilon(1e-15));
  CHECK(m.B()(1, 1) == 0.1);
  CHECK(m.B()(0, 1) == 0.0);
  CHECK(m.m_load() == 0.3);
  CHECK(m.g0() == 3.7);
  const auto f = nrplanar::Model<double, 3>::uniform();
  CHECK(f.n() == 3);
}

TEST_CASE("cast keeps every parameter") {
  const auto m = Modeld::uniform(3, 0.7, 1.5, 0.2, 0.4, 9.0);
  const auto f = m.cast<float>();
  CHECK(f.n() == 3);
  CHECK(f.L()(1) == 0.7f);
  CHECK(f.B()(2, 2) == 0.2f);
  CHECK(f.m_load() == 0.4f);
  CHECK(f.g0() == 9.0f);
}

TEST_CASE("four-argument constructor has no friction, no load, standard gravity") {
  const Modeld m(v3(1, 1, 1), v3(.5, .5, .5), v3(1, 1, 1), v3(.1, .1, .1));
  CHECK(m.B().isZero(0));
  CHECK(m.m_load() == 0.0);
  CHECK(m.g0() == 9.81);
}

TEST_CASE("invalid parameters are rejected, naming the parameter and the index") {
  const Eigen::VectorXd ok = v3(1, 1, 1);
  const Eigen::MatrixXd B0 = Eigen::MatrixXd::Zero(3, 3);
  CHECK_THAT(error_of([&] { Modeld(v3(1, -2, 1), ok, ok, ok); }), Contains("L[1]") && Contains("> 0"));
  CHECK_THAT(error_of([&] { Modeld(v3(1, 0, 1), ok, ok, ok); }), Contains("L[1]"));
  CHECK_THAT(error_of([&] { Modeld(ok, v3(1, 1, kNaN), ok, ok); }), Contains("Lc[2]") && Contains("finite"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, v3(kInf, 1, 1), ok); }), Contains("m[0]") && Contains("finite"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, v3(1, -1e-3, 1), ok); }), Contains("m[1]") && Contains(">= 0"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, v3(1, 1, -1)); }), Contains("I[2]"));
  CHECK_THAT(error_of([&] { Modeld(ok, Eigen::Vector2d(1, 1), ok, ok); }), Contains("Lc") && Contains("size 3"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, Eigen::Vector4d::Ones()); }), Contains("I") && Contains("got 4"));
  CHECK_THAT(error_of([&] { Modeld(Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::VectorXd(0)); }),
             Contains("L"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, Eigen::MatrixXd::Zero(2, 3)); }), Contains("B") && Contains("(3, 3)"));
  Eigen::MatrixXd Bns = B0;
  Bns(0, 2) = 0.1;
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, Bns); }), Contains("B[2,0]") && Contains("symmetric"));
  Eigen::MatrixXd Bneg = Eigen::Vector3d(1, -0.5, 1).asDiagonal();
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, Bneg); }), Contains("B") && Contains("semidefinite"));
  Eigen::MatrixXd Bnan = B0;
  Bnan(1, 1) = kNaN;
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, Bnan); }), Contains("B[1,1]"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, B0, -1.0); }), Contains("m_load"));
  CHECK_THAT(error_of([&] { Modeld(ok, ok, ok, ok, B0, 0.0, kNaN); }), Contains("g0"));
  const Eigen::VectorXd two = Eigen::Vector2d(1, 1);
  CHECK_THAT(error_of([&] { nrplanar::Model<double, 3>(two, two, two, two); }),
             Contains("L") && Contains("size 3"));
  CHECK_THAT(error_of([&] { Modeld::uniform(0); }), Contains("n"));
  CHECK_THAT(error_of([&] { nrplanar::Model<double, 3>::uniform(4); }), Contains("n"));
  // a negative centre-of-mass distance is a valid design (counterweight behind the joint), and g0 may be negative
  CHECK_NOTHROW(Modeld(ok, v3(-0.2, 0.5, 0.5), ok, ok, B0, 0.0, -9.81));
}

TEST_CASE("algorithms reject states of the wrong size, naming the argument") {
  const auto m = Modeld::uniform(3);
  nrplanar::Data<double> d(m);
  CHECK_THAT(error_of([&] { nrplanar::kinmodel(m, d, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()); }),
             Contains("q") && Contains("size 3"));
  CHECK_THAT(error_of([&] { nrplanar::dynmodel(m, d, Eigen::Vector3d::Zero(), Eigen::Vector4d::Zero()); }),
             Contains("qd") && Contains("got 4"));
  const auto m4 = Modeld::uniform(4);
  CHECK_THAT(error_of([&] { nrplanar::kinmodel(m4, d, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()); }),
             Contains("data"));
}
