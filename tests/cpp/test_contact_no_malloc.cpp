// No heap allocation in the contact evaluations, the force sensor and joint_torques once the Contact exists, fixed
// and dynamic N. Two guards, as in test_clearance_no_malloc.cpp: EIGEN_RUNTIME_NO_MALLOC with a throwing eigen_assert
// (NDEBUG silences the plain one), both before any Eigen include, and a counting global operator new.
#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x)                     \
  do {                                      \
    if (!(x)) throw std::runtime_error(#x); \
  } while (0)

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include <nrplanar/world/contact.hpp>
#include <nrplanar/world/force_sensor.hpp>
#include <nrplanar/world/joint_torques.hpp>

namespace {
std::atomic<long> allocations{0};
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++allocations;
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

using namespace nrplanar;

namespace {
struct NoMalloc {
  long before = allocations.load();
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  long count() const { return allocations.load() - before; }
};

World<double> mixed_world() {
  World<double> w;
  Circle<double> c;
  c.center << 0.8, 0.3;
  c.radius = 0.2;
  w.add(c);
  Segment<double> s;
  s.a << -0.5, 1.0;
  s.b << 1.0, 1.2;
  w.add(s);
  Polygon<double> p;
  p.vertices.resize(2, 4);
  p.vertices << 0.2, 0.6, 0.7, 0.1,  //
      -0.6, -0.5, -0.1, -0.2;
  w.add(p);
  return w;
}

template <int N>
void check_calls(int n, bool links) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto model = Model<double, N>::uniform(n, 0.4);
  ContactParams<double> p;
  p.links = links;
  Contact<double, N> contact(model, mixed_world(), p);
  Data<double, N> data(model);
  ForceSensorParams<double> sp;
  sp.time_constant = 0.01;
  sp.noise = 0.1;
  const ForceSensor<double> sensor(sp);
  const Vector q = Vector::LinSpaced(n, 0.2, 0.7), qd = Vector::LinSpaced(n, -0.5, 0.5);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(contact.size(), 1e-5);
  Eigen::VectorXd g(contact.roots());
  Vector grad(n), tau(n);
  Eigen::Vector2d s(1, 2), sd;
  long count = -1;
  bool threw = false;
  {
    NoMalloc guard;  // no Catch macros inside: they may allocate themselves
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
