// No heap allocation in the clearance queries once the World and the Clearance workspace exist, fixed and dynamic
// N. Two guards: EIGEN_RUNTIME_NO_MALLOC with a throwing eigen_assert (NDEBUG silences the plain one), both before
// any Eigen include, for Eigen's own allocations; and a counting global operator new for everything else
// (std::vector, std::string, lambdas).
#include "counting_new.hpp"
#include "scene.hpp"

#include <catch2/catch.hpp>

#include <vector>

#include <nrplanar/world/clearance.hpp>

using namespace nrplanar;

namespace {
template <int N>
void check_queries(int n) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto model = Model<double, N>::uniform(n, 0.4);
  Data<double, N> data(model);
  Clearance<double, N> out(model);
  const World<double> world = georef::mixed_world();
  const Vector q = Vector::LinSpaced(n, 0.2, 0.7);
  const Eigen::Vector2d p0(0, 0), p1(1, 0.5);
  long count = -1;
  bool threw = false;
  {
    CountingNoMalloc guard;  // no Catch macros inside: they may allocate themselves
    try {
      clearance(model, data, q, world, 0.0, out);
      clearance(model, data, q, world, 0.05, out);
      clearance(model, data, 2.0 * q, world, 0.05, out);  // an expression, no temporary
      clearance(model, data, world, 0.05, out);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < world.size(); ++j) pair_clearance(model, data, k, j, world, 0.01, out);
      proximity(p0, p1, world.disks()[0], 0.0);
      proximity(p0, p1, world.convex()[1], 0.0);
    } catch (const std::exception&) {
      threw = true;
    }
    count = guard.count();
  }
  INFO("n = " << n);
  CHECK(!threw);
  CHECK(count == 0);
}
}  // namespace

TEST_CASE("the guards catch an allocation") {
  CountingNoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
  Eigen::internal::set_is_malloc_allowed(true);
  const long before = allocations().load();
  std::vector<double> v(100, 1.0);
  const long after = allocations().load();
  CHECK(v[99] == 1.0);
  CHECK(after == before + 1);
}

TEST_CASE("clearance queries allocate nothing, fixed N") {
  check_queries<1>(1);
  check_queries<6>(6);
  check_queries<20>(20);
}

TEST_CASE("clearance queries allocate nothing, dynamic N") {
  for (int n : {1, 7, 40}) check_queries<Eigen::Dynamic>(n);
}
