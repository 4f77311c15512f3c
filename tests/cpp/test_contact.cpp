// Compliant contact (world/contact_law.hpp, point_proximity.hpp, contact.hpp) against independent routes: the laws
// against their formulas written out here, the geometry against geometry_reference.hpp (perpendicular feet,
// crossing-number inside test, Minkowski hulls), velocities and Jacobians of the contact point as a material point
// of its link differentiated by AutoDiff through harness.hpp's link-by-link kinematics, the depth's gradient
// against AutoDiff through the same code and central differences of the reference depth, and the energy
// bookkeeping d/dt (V_n + V_t) + D = -P along random states. Worst errors are printed at exit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nrplanar/world/contact.hpp>

#include "geometry_reference.hpp"
#include "harness.hpp"
#include "scene.hpp"

using namespace nrplanar;
using georef::Pts;
using georef::RefShape;
using georef::Scene;
using georef::V2;
using harness::AD1;
using harness::VecX;
using harness::within;

namespace {

template <typename S>
ContactParams<S> cast_params(const ContactParams<double>& p) {
  ContactParams<S> c;
  c.stiffness = S(p.stiffness);
  c.damping = S(p.damping);
  c.friction = S(p.friction);
  c.exponent = S(p.exponent);
  c.tangential_stiffness = S(p.tangential_stiffness);
  c.tangential_damping = S(p.tangential_damping);
  c.radius = S(p.radius);
  c.links = p.links;
  return c;
}

/// Signed distance of the point x, or of the segment [x, x1], to the shape by the reference routes.
double ref_distance(const V2& x, const RefShape& s) {
  if (s.shape == Shape::circle) return (x - s.c).norm() - s.R;
  if (s.shape == Shape::segment) return georef::point_segment(x, s.pts[0], s.pts[1]);
  const double b = georef::to_boundary(x, s.pts);
  return georef::inside_polygon(x, s.pts) ? -b : b;
}
double ref_distance(const V2& p0, const V2& p1, const RefShape& s) {
  if (s.shape == Shape::circle) return georef::point_segment(s.c, p0, p1) - s.R;
  return georef::signed_distance(p0, p1, s.pts);
}

/// A shape whose boundary passes at `gap` from x along the unit direction u (x outside, gap > 0).
RefShape shape_near(Shape kind, const V2& x, const V2& u, double gap, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  RefShape s;
  s.shape = kind;
  if (kind == Shape::circle) {
    s.R = 0.05 + 0.3 * U(rng);
    s.c = x - (s.R + gap) * u;
  } else if (kind == Shape::segment) {
    const V2 foot = x - gap * u, along(-u.y(), u.x());
    const double len = 0.2 + U(rng), at = 0.1 + 0.8 * U(rng);
    s.pts = {foot - at * len * along, foot + (1 - at) * len * along};
  } else {
    const double size = 0.1 + 0.3 * U(rng);
    Pts v = georef::random_polygon(rng, 3 + static_cast<int>(5 * U(rng)), x - 2.5 * size * u, size, U(rng) < 0.5);
    // slide it along the normal at its closest point until that point is `gap` away (it stays the closest point)
    double best = std::numeric_limits<double>::infinity();
    V2 o = V2::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) {
      const V2 a = v[i], b = v[(i + 1) % v.size()], d = b - a;
      const double t = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((x - (a + t * d)).norm() < best) {
        best = (x - (a + t * d)).norm();
        o = a + t * d;
      }
    }
    const V2 shift = (best - gap) * (x - o) / best;
    for (V2& p : v) p += shift;
    s.pts = v;
  }
  return s;
}

const Shape kinds[] = {Shape::circle, Shape::segment, Shape::polygon};

/// A random test case: an arm, a state, one shape of kind `kind` near the tip or near a random link.
struct Case {
  Modeld model = Modeld::uniform(1);
  VecX q, qd, z;
  Scene scene;
  ContactParams<double> params;
  int link = 0;  ///< the link the shape was placed near
};

Case random_case(std::mt19937& rng, int trial, bool links) {
  std::uniform_real_distribution<double> U(0, 1);
  Case c;
  const int n = 1 + trial % 5;
  c.model = harness::random_model(n, rng);
  c.q = harness::random_vector(n, rng);
  c.qd = harness::random_vector(n, rng, 1.5);
  c.params.links = links;
  c.params.radius = 0.01 + 0.05 * U(rng);
  c.params.exponent = (trial % 3 == 0) ? 1.0 : 1.0 + 1.5 * U(rng);
  c.params.friction = 0.8 * U(rng);
  c.params.damping = 1e5 * U(rng) * (trial % 4 == 1 ? 100 : 1);  // sometimes enough for the clamp to act
  const double r = c.params.radius;
  c.link = links ? static_cast<int>(U(rng) * n) : n - 1;
  const V2 j0 = harness::joint<double>(c.model, c.q, c.link), j1 = harness::joint<double>(c.model, c.q, c.link + 1);
  const double s = links ? 0.2 + 0.6 * U(rng) : 1.0;
  const V2 x = j0 + s * (j1 - j0), e = (j1 - j0).normalized();
  const double a = (links ? 1.0 : 3.0) * (U(rng) - 0.5);  // off the link's normal (any direction at the tip)
  const V2 u = std::cos(a) * V2(-e.y(), e.x()) + std::sin(a) * e;
  c.scene.add(shape_near(kinds[trial % 3], x, u, r * (0.1 + 1.6 * U(rng)), rng));  // in contact about 1 in 2
  c.z = VecX::Zero(links ? n : 1);
  return c;
}

/// Sets each pair's z so that its trial force is `factor` times its bound (stick below 1, slip above) at (q, qd).
void set_bristles(Case& c, double factor) {
  Contact<double> contact(c.model, c.scene.world, c.params);
  contact.compute(c.q, c.qd, c.z);
  for (int i = 0; i < contact.size(); ++i) {
    const auto& p = contact.pair(i);
    const double target = factor * p.bound * (i % 2 ? -1 : 1);
    c.z(i) = (target - c.params.tangential_damping * (p.mode == ContactMode::separated ? 0.0 : p.slip_velocity)) /
             c.params.tangential_stiffness;
  }
}

}  // namespace

TEST_CASE("contact parameters: the defaults pass, bad values name the field") {
  ContactParams<double> p;
  CHECK_NOTHROW(catalog::check(p));
  const auto field_of = [](ContactParams<double> bad) {
    try {
      catalog::check(bad);
    } catch (const ParameterError& e) {
      return e.field() + " | " + e.what();
    }
    return std::string("no error");
  };
  ContactParams<double> bad = p;
  bad.stiffness = -1;
  CHECK(field_of(bad) == "stiffness | stiffness: must be > 0, got -1");
  bad = p;
  bad.friction = std::numeric_limits<double>::quiet_NaN();
  CHECK(field_of(bad) == "friction | friction: must be finite, got nan");
  bad = p;
  bad.exponent = 0.5;
  CHECK(field_of(bad) == "exponent | exponent: must be >= 1, got 0.5");
  bad = p;
  bad.tangential_damping = 0;
  CHECK(field_of(bad) == "tangential_damping | tangential_damping: must be > 0, got 0");
  bad = p;
  bad.damping = -3;
  CHECK(field_of(bad).rfind("damping |", 0) == 0);
  bad = p;
  bad.radius = std::numeric_limits<double>::infinity();
  CHECK(field_of(bad).rfind("radius |", 0) == 0);

  // the Contact refuses them too, and a wall with a point-sized tip
  const Modeld arm = Modeld::uniform(2);
  World<double> world;
  Segment<double> wall;
  wall.a << -1, 0.5;
  wall.b << 1, 0.5;
  world.add(wall);
  bad = p;
  bad.friction = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(Contact<double>(arm, world, bad), ParameterError);
  bad = p;
  bad.radius = 0;
  try {
    Contact<double> c(arm, world, bad);
    FAIL("a wall with radius 0 was accepted");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "radius");
    CHECK_THAT(e.what(), Catch::Contains("obstacle 0"));
  }
  World<double> disks;
  Circle<double> disk;
  disk.center << 1, 1;
  disk.radius = 0.2;
  disks.add(disk);
  CHECK_NOTHROW(Contact<double>(arm, disks, bad));  // a point may press on a disk
}

TEST_CASE("Hunt-Crossley: the formula, never negative, continuous at onset, its energy and dissipation") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  ContactParams<double> c;
  for (int trial = 0; trial < 2000; ++trial) {
    c.exponent = trial % 4 == 0 ? 1.0 : trial % 4 == 1 ? 2.0 : 1.0 + 2.0 * U(rng);
    c.stiffness = std::pow(10.0, 3 + 3 * U(rng));
    c.damping = c.stiffness * 5 * U(rng);
    const double delta = 0.01 * (U(rng) - 0.2), deltad = 2 * (U(rng) - 0.5);
    const double Fn = normal_force(c, delta, deltad);
    const double expected =
        delta > 0 ? std::max(0.0, c.stiffness * std::pow(delta, c.exponent) + c.damping * std::pow(delta, c.exponent) * deltad)
                  : 0.0;
    const double scale = std::pow(std::abs(delta), c.exponent) * (c.stiffness + c.damping * std::abs(deltad));
    CHECK(within("F_n vs k delta^p + lambda delta^p deltad", std::abs(Fn - expected) / scale, 1e-14));
    CHECK(Fn >= 0);
    // V_n' = k delta^p (central differences), D_n = lambda delta^p deltad^2 >= 0 unless clamped
    if (delta > 1e-5) {
      const double h = 1e-7 * delta;
      const double dV = (normal_potential(c, delta + h) - normal_potential(c, delta - h)) / (2 * h);
      CHECK(within("dV_n/ddelta vs k delta^p", std::abs(dV - c.stiffness * std::pow(delta, c.exponent)) /
                                                   (c.stiffness * std::pow(delta, c.exponent)), 1e-7));
      const double D = normal_dissipation(c, delta, deltad, Fn);
      CHECK(D >= 0);
      if (c.stiffness + c.damping * deltad > 0)
        CHECK(within("D_n vs lambda delta^p deltad^2", std::abs(D - c.damping * std::pow(delta, c.exponent) * deltad * deltad) /
                                                           std::max(1e-12, std::abs(D)), 1e-12));
    }
  }
  // continuity at onset: F_n <= delta^p (k + lambda |deltad|) -> 0 for any approach speed, unlike a Kelvin-Voigt
  // spring-damper, which jumps to c deltad
  c = ContactParams<double>();
  for (double deltad : {0.01, 1.0, 10.0}) {
    double previous = std::numeric_limits<double>::infinity();
    for (double delta : {1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 1e-13, 1e-15}) {
      const double Fn = normal_force(c, delta, deltad);
      CHECK(Fn <= delta * (c.stiffness + c.damping * deltad) * (1 + 1e-15));
      CHECK(Fn < previous);
      previous = Fn;
    }
    CHECK(previous < 1e-8);
    CHECK(normal_force(c, 0.0, deltad) == 0.0);
    CHECK(normal_force(c, -1e-15, deltad) == 0.0);
  }
  CHECK(normal_force(c, 1e-3, -0.2) == 0.0);  // withdrawing faster than k / lambda = 0.1 m/s: clamped, no pull
}

TEST_CASE("friction law: exact stick below the bound, |f| = bound in slip, continuous across, dissipative") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  ContactParams<double> c;
  int sticks = 0, slips = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    c.tangential_stiffness = std::pow(10.0, 2 + 4 * U(rng));
    c.tangential_damping = std::pow(10.0, 4 * U(rng) - 1);
    const double bound = 20 * U(rng) * (trial % 10 != 0);  // sometimes no normal force
    const double z = 2 * bound / c.tangential_stiffness * (U(rng) - 0.5) + 1e-4 * (U(rng) - 0.5);
    const double vt = 0.5 * (U(rng) - 0.5);
    const auto s = friction(c, bound, z, vt);
    const double trial_force = c.tangential_stiffness * z + c.tangential_damping * vt;
    CHECK(s.trial == trial_force);
    if (std::abs(trial_force) < bound) {
      ++sticks;
      CHECK(s.stick);
      CHECK(s.zd == vt);  // exactly: the anchor z_anchor = x_t - z does not move
      CHECK(s.force == trial_force);
    } else {
      ++slips;
      CHECK(!s.stick);
      CHECK(std::abs(s.force) == bound);
      CHECK((bound == 0 || (s.force > 0) == (trial_force > 0)));
      CHECK(within("slip: zd = (f - k_t z) / c_t", std::abs(s.zd - (s.force - c.tangential_stiffness * z) / c.tangential_damping) /
                                                       std::max(1e-300, std::abs(s.zd)), 1e-14));
    }
    // the power balance of the bristle: -P_t = dV_t/dt + D_t with P_t = -f v_t, and D_t >= 0
    const double D = tangential_dissipation(c, s, vt);
    CHECK(D >= -1e-12 * std::abs(s.force * vt));
    const double dV = c.tangential_stiffness * z * s.zd, balance = s.force * vt - (dV + D);
    CHECK(within("bristle: -P_t - dV_t/dt - D_t",
                 std::abs(balance) / (std::abs(s.force * vt) + std::abs(dV) + std::abs(D) + 1e-300), 1e-14));
  }
  CHECK(sticks > 1000);
  CHECK(slips > 1000);
  // continuity on |f*| = bound: both sides give f and zd within O(eps)
  c = ContactParams<double>();
  const double bound = 3.0, vt = 0.02;
  for (double sign : {1.0, -1.0}) {
    const double z_edge = (sign * bound - c.tangential_damping * vt) / c.tangential_stiffness;
    const double eps = 1e-12;
    const auto in = friction(c, bound, z_edge - sign * eps, vt), out = friction(c, bound, z_edge + sign * eps, vt);
    CHECK(in.stick);
    CHECK(!out.stick);
    CHECK(std::abs(in.force - out.force) <= 2 * c.tangential_stiffness * eps);
    CHECK(std::abs(in.zd - out.zd) <= 2 * eps * c.tangential_stiffness / c.tangential_damping + 1e-15);
  }
  // without normal force the bristle relaxes at its own time constant and carries nothing
  const auto free = friction(c, 0.0, 1e-4, 0.3);
  CHECK(free.force == 0.0);
  CHECK(free.zd == Approx(-1e-4 * c.tangential_stiffness / c.tangential_damping).epsilon(1e-15));
}

TEST_CASE("point proximity: signed distance, closest point and normal against the reference routes") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  int inside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Scene s;
    const V2 x(U(rng), U(rng)), u = V2(U(rng), U(rng)).normalized();
    RefShape shape = shape_near(kinds[trial % 3], x, u, 0.05, rng);
    if (trial % 2) {  // move it anywhere, so that points inside polygons and circles come up too
      const V2 shift(0.3 * U(rng), 0.3 * U(rng));
      shape.c += shift;
      for (V2& p : shape.pts) p += shift;
    }
    s.add(shape);
    const Proximity<double> p = s.world.shape(0) == Shape::circle ? proximity(x, s.world.disks()[0])
                                                                   : proximity(x, s.world.convex()[0]);
    const double d = ref_distance(x, shape);
    inside += d < 0;
    CHECK(within("point: distance vs reference", std::abs(p.distance - d), 1e-12));
    CHECK(p.link_point == x);
    const double on = shape.shape == Shape::circle ? std::abs((p.obstacle_point - shape.c).norm() - shape.R)
                                                   : georef::to_boundary(p.obstacle_point, shape.pts);
    CHECK(within("point: closest point on the boundary", on, 1e-12));
    CHECK(within("point: |x - o| = |distance|", std::abs((x - p.obstacle_point).norm() - std::abs(p.distance)), 1e-12));
    CHECK(within("point: unit normal", std::abs(p.normal.norm() - 1), 1e-15));
    if (std::abs(p.distance) > 1e-9)
      CHECK(within("point: normal along o -> x (outside), x -> o (inside)",
                   (p.normal - (x - p.obstacle_point).normalized() * (p.distance > 0 ? 1 : -1)).norm(), 1e-9));
  }
  CHECK(inside > 100);
}

TEST_CASE("contact pairs of the tip and of links: geometry, velocities, forces and tau_c against independent routes") {
  std::mt19937 rng(1);
  int touching = 0, sticking = 0, slipping = 0, clamped = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool links = trial % 2;
    Case cs = random_case(rng, trial, links);
    set_bristles(cs, trial % 3 == 0 ? 0.5 : trial % 3 == 1 ? 1.7 : 0.0);
    const ContactParams<double>& P = cs.params;
    Contact<double> contact(cs.model, cs.scene.world, P);
    contact.compute(cs.q, cs.qd, cs.z);
    const int n = cs.model.n();
    VecX tau = VecX::Zero(n);
    V2 total = V2::Zero(), tip = V2::Zero();
    for (int i = 0; i < contact.size(); ++i) {
      const ContactPair<double>& c = contact.pair(i);
      const RefShape& shape = cs.scene.ref[c.obstacle];
      const V2 j0 = harness::joint<double>(cs.model, cs.q, c.link), j1 = harness::joint<double>(cs.model, cs.q,
          c.link + 1);
      const double d = links ? ref_distance(j0, j1, shape) : ref_distance(j1, shape);
      CHECK(c.link == (links ? c.element : n - 1));
      if (std::abs(c.depth - (P.radius - d)) > 1e-9) {
        // only out of reach, against the circle around the obstacle: a lower bound of the distance
        CHECK(P.radius - d < 0);
        CHECK(c.depth < 0);
        CHECK(c.depth >= P.radius - d - 1e-12);
        CHECK(c.mode == ContactMode::separated);
        continue;
      }
      CHECK(within("depth vs reference distance", std::abs(c.depth - (P.radius - d)), 1e-12));
      CHECK(within("centre on the element", links ? georef::point_segment(c.centre, j0, j1) : (c.centre - j1).norm(), 1e-12));
      const double on = shape.shape == Shape::circle ? std::abs((c.point - shape.c).norm() - shape.R)
                                                     : georef::to_boundary(c.point, shape.pts);
      CHECK(within("contact point on the obstacle's boundary", on, 1e-12));
      CHECK(std::abs(c.tangent.dot(c.normal)) < 1e-15);
      CHECK(std::abs(c.tangent.x() * c.normal.y() - c.tangent.y() * c.normal.x() + 1) < 1e-15);  // t = e_z x n
      // rates of the material points of the link at c and p, by AutoDiff through the reference kinematics
      const V2 vc = harness::material_rate(cs.model, cs.q, cs.qd, c.link, c.centre);
      const V2 vp = harness::material_rate(cs.model, cs.q, cs.qd, c.link, c.point);
      CHECK(within("depth rate = -n . v_c", std::abs(c.depth_rate + c.normal.dot(vc)) / (1 + vc.norm()), 1e-12));
      CHECK(within("n . v_p = n . v_c", std::abs(c.normal.dot(vp) - c.normal.dot(vc)) / (1 + vc.norm()), 1e-12));
      CHECK(within("slip velocity = t . v_p", std::abs(c.slip_velocity - c.tangent.dot(vp)) / (1 + vp.norm()), 1e-12));
      if (c.depth <= 0) {
        CHECK(c.mode == ContactMode::separated);
        CHECK(c.force.norm() == 0);
        continue;
      }
      ++touching;
      const double Fn = std::pow(c.depth, P.exponent) * std::max(0.0, P.stiffness + P.damping * c.depth_rate);
      clamped += P.stiffness + P.damping * c.depth_rate < 0;
      CHECK(within("F_n in the pair", std::abs(c.normal_force - Fn) / std::max(1e-9, Fn), 1e-12));
      const double ftr = P.tangential_stiffness * cs.z(i) + P.tangential_damping * c.slip_velocity;
      const double f = std::clamp(ftr, -P.friction * Fn, P.friction * Fn);
      CHECK(within("f in the pair", std::abs(c.friction.force - f) / std::max(1e-9, std::abs(f)), 1e-12));
      CHECK((c.mode == ContactMode::stick) == (std::abs(ftr) < P.friction * c.normal_force));
      sticking += c.mode == ContactMode::stick;
      slipping += c.mode == ContactMode::slip;
      CHECK(within("F = F_n n - f t", (c.force - (c.normal_force * c.normal - c.friction.force * c.tangent)).norm(), 1e-15 * (1 + Fn)));
      CHECK(within("power = F . v_p", std::abs(c.power - c.force.dot(vp)) / (1 + std::abs(c.force.dot(vp))), 1e-12));
      // J_p^T F with the columns of J_p by AutoDiff of the material point
      for (int j = 0; j < n; ++j) tau(j) += c.force.dot(harness::material_rate(cs.model, cs.q, VecX::Unit(n, j),
          c.link, c.point));
      total += c.force;
      if (c.link == n - 1) tip += c.force;
    }
    CHECK(within("tau_c vs J_p^T F (AutoDiff Jacobian)", harness::rel_err(contact.tau(), tau, 1.0), 1e-12));
    CHECK(within("power = qd . tau_c", std::abs(contact.power() - cs.qd.dot(contact.tau())) / (1 + std::abs(contact.power())), 1e-12));
    CHECK(within("total force", (contact.force() - total).norm(), 1e-12));
    CHECK(within("tip force", (contact.tip_force() - tip).norm(), 1e-12));
    for (int i = 0; i < contact.size(); ++i) CHECK(contact.zd()(i) == contact.pair(i).friction.zd);
  }
  CHECK(touching > 150);
  CHECK(sticking > 30);
  CHECK(slipping > 30);
  CHECK(clamped > 3);
}

TEST_CASE("the depth's gradient against AutoDiff through the same code and central differences of the reference") {
  std::mt19937 rng(2);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const bool links = trial % 2;
    Case cs = random_case(rng, trial, links);
    const int n = cs.model.n();
    Contact<double> contact(cs.model, cs.scene.world, cs.params);
    contact.compute(cs.q, cs.qd, cs.z);
    // AutoDiff: one directional derivative per joint, through the same code on AD1
    const auto amodel = cs.model.cast<AD1>();
    const World<AD1> aworld = cs.scene.world.cast<AD1>();
    std::vector<Contact<AD1>> directional;
    for (int j = 0; j < n; ++j) {
      directional.emplace_back(amodel, aworld, cast_params<AD1>(cs.params));
      directional.back().compute(harness::along(cs.q, VecX::Unit(n, j)), harness::constant(cs.qd),
          harness::constant(cs.z));
    }
    VecX grad(n);
    for (int i = 0; i < contact.size(); ++i) {
      const ContactPair<double>& c = contact.pair(i);
      contact.depth_gradient(i, grad);
      VecX ad(n);
      for (int j = 0; j < n; ++j) ad(j) = directional[j].pair(i).depth.derivatives()(0);
      INFO("trial " << trial << " links " << links << " depth " << c.depth << "\ngrad " << grad.transpose() << "\nad   "
           << ad.transpose());
      CHECK(within("depth gradient vs AutoDiff", harness::rel_err(grad, ad, 1.0), 1e-11));
      // central differences of the reference depth, where both one-sided differences agree (no kink in between)
      const RefShape& shape = cs.scene.ref[c.obstacle];
      const auto ref_depth = [&](const VecX& q) {
        const V2 j0 = harness::joint<double>(cs.model, q, c.link), j1 = harness::joint<double>(cs.model, q, c.link + 1);
        return cs.params.radius - (links ? ref_distance(j0, j1, shape) : ref_distance(j1, shape));
      };
      const double h = 1e-6, d0 = ref_depth(cs.q);
      if (std::abs(d0 - c.depth) > 1e-9) continue;  // evaluated against the circle around the obstacle (far)
      for (int j = 0; j < n; ++j) {
        const double up = ref_depth(cs.q + h * VecX::Unit(n, j)), down = ref_depth(cs.q - h * VecX::Unit(n, j));
        if (std::abs((up - d0) - (d0 - down)) > 1e-9) continue;  // a kink within h
        INFO("trial " << trial << " links " << links << " shape " << int(shape.shape) << " depth " << c.depth << " n " << n
             << " j " << j << " grad " << grad(j) << " fd " << (up - down) / (2 * h) << " ad " << ad(j));
        // the truncation h^2 f''' / 6 grows as L^3 / d^2 near a corner (d = r - delta ~ 1 cm): a few 1e-8
        CHECK(within("depth gradient vs central differences", std::abs(grad(j) - (up - down) / (2 * h)), 1e-7));
        ++checked;
      }
      // and the rate: deltad = grad . qd
      CHECK(within("depth rate = grad . qd", std::abs(c.depth_rate - grad.dot(cs.qd)) / (1 + std::abs(c.depth_rate)), 1e-12));
    }
  }
  CHECK(checked > 300);
}

TEST_CASE("energy bookkeeping: d/dt (V_n + V_t) + D = -P along random states, by AutoDiff and finite differences") {
  std::mt19937 rng(3);
  int states = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool links = trial % 2;
    Case cs = random_case(rng, trial, links);
    set_bristles(cs, trial % 3 == 0 ? 0.5 : trial % 3 == 1 ? 1.7 : 0.0);
    Contact<double> contact(cs.model, cs.scene.world, cs.params);
    contact.compute(cs.q, cs.qd, cs.z);
    const VecX zd = contact.zd();
    // V(q + t qd, z + t zd) differentiated at t = 0
    const auto amodel = cs.model.cast<AD1>();
    Contact<AD1> acontact(amodel, cs.scene.world.cast<AD1>(), cast_params<AD1>(cs.params));
    Eigen::Matrix<AD1, Eigen::Dynamic, 1> za(contact.size());
    for (int i = 0; i < contact.size(); ++i) za(i) = AD1(cs.z(i), Eigen::Matrix<double, 1, 1>(zd(i)));
    acontact.compute(harness::along(cs.q, cs.qd), harness::constant(cs.qd), za);
    const double dVdt = acontact.potential_energy().derivatives()(0);
    const double P = contact.power(), D = contact.dissipation();
    const double scale = std::abs(P) + std::abs(D) + std::abs(dVdt) + 1e-300;
    CHECK(D >= -1e-12 * scale);
    CHECK(within("dV/dt + D + P (AutoDiff)", std::abs(dVdt + D + P) / scale, 1e-12));
    // per pair too
    for (int i = 0; i < contact.size(); ++i) {
      const auto& c = contact.pair(i);
      const double s = std::abs(c.power) + std::abs(c.dissipation) + 1e-300;
      CHECK(within("pair: dV/dt + D + P (AutoDiff)",
                   std::abs(acontact.pair(i).potential.derivatives()(0) + c.dissipation + c.power) / s, 1e-12));
    }
    // central differences of the potential along the same motion, where no kink lies within h
    const double h = 1e-7;
    Contact<double> probe(cs.model, cs.scene.world, cs.params);
    const auto V = [&](double t) {
      probe.compute(VecX(cs.q + t * cs.qd), cs.qd, VecX(cs.z + t * zd));
      return probe.potential_energy();
    };
    const double v0 = V(0), up = V(h), down = V(-h);
    if (std::abs((up - v0) - (v0 - down)) <= 1e-6 * std::abs(up - down) + 1e-18)
      CHECK(within("dV/dt + D + P (central differences)", std::abs((up - down) / (2 * h) + D + P) / scale, 1e-6));
    states += contact.potential_energy() > 0;
  }
  CHECK(states > 300);
}

TEST_CASE("switching functions: their signs mark contact, the clamp, stick and slip, and a wall's crossing") {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 400; ++trial) {
    Case cs = random_case(rng, trial, trial % 2);
    set_bristles(cs, trial % 2 ? 0.5 : 1.5);
    Contact<double> contact(cs.model, cs.scene.world, cs.params);
    contact.compute(cs.q, cs.qd, cs.z);
    VecX g(contact.roots());
    contact.switching(g);
    for (int i = 0; i < contact.size(); ++i) {
      const auto& c = contact.pair(i);
      CHECK(g(4 * i) == c.depth);
      CHECK((g(4 * i) > 0) == (c.mode != ContactMode::separated));
      if (c.mode == ContactMode::separated) {
        CHECK(g(4 * i + 1) > 0);
        CHECK(g(4 * i + 2) < 0);
      } else {
        CHECK((g(4 * i + 1) > 0) == (c.normal_force > 0));
        CHECK((g(4 * i + 2) > 0) == (c.mode == ContactMode::stick));
      }
      const RefShape& shape = cs.scene.ref[c.obstacle];
      if (shape.shape != Shape::segment) {
        CHECK(g(4 * i + 3) == 1.0);
        CHECK(!c.through);
      } else if (cs.params.links) {  // the link's signed centre distance: its centre line crosses the wall below 0
        CHECK(g(4 * i + 3) == Approx(cs.params.radius - c.depth).margin(1e-15));
        CHECK(c.through);
      } else {  // the tip ball's centre against the wall's line, and whether its foot lies on the wall
        const V2 a = shape.pts[0], e = shape.pts[1] - shape.pts[0];
        const double line = georef::cross(e, c.centre - a) / e.norm(), foot = (c.centre - a).dot(e) / e.squaredNorm();
        CHECK(std::abs(std::abs(g(4 * i + 3)) - std::abs(line)) < 1e-15);
        CHECK(c.through == (foot >= 0 && foot <= 1));
      }
    }
  }
  // the force is continuous at onset: the tip of a 1-R arm rotating into a wall at 1 rad/s
  ContactParams<double> p;
  const Modeld arm = Modeld::uniform(1, 1.0);
  World<double> world;
  Segment<double> wall;
  wall.a << 1.0 + p.radius, -1;  // the tip ball touches at q = 0
  wall.b << 1.0 + p.radius, 1;
  world.add(wall);
  Contact<double> contact(arm, world, p);
  const VecX qd = VecX::Constant(1, 1.0), z = VecX::Zero(1);
  for (double q : {-1e-9, 0.0, 1e-9}) {  // the tip moves along +y, the wall is at x = 1 + r: grazing
    contact.compute(VecX::Constant(1, q), qd, z);
    CHECK(contact.force().norm() < 1e-9);
  }
  wall.a << 0.995 + p.radius, -1;  // now at an angle: the wall at x = 0.995 + r, touched at q = acos(0.995) by a
  wall.b << 0.995 + p.radius, 1;   // tip turning clockwise (qd < 0) into it at 0.1 m/s
  World<double> world2;
  world2.add(wall);
  Contact<double> c2(arm, world2, p);
  const double q_touch = std::acos(0.995);
  for (double dq : {1e-10, 1e-12, 1e-14}) {
    c2.compute(VecX::Constant(1, q_touch + dq), -qd, z);
    CHECK(c2.force().norm() == 0);
    c2.compute(VecX::Constant(1, q_touch - dq), -qd, z);
    CHECK(c2.pair(0).mode != ContactMode::separated);
    CHECK(c2.force().norm() <= 2 * dq * std::sin(q_touch) * (p.stiffness + p.damping * 0.1) * (1 + p.friction));
  }
}

TEST_CASE("float, fixed N and AutoDiff instantiate; fixed and dynamic N agree") {
  const Modeld arm = Modeld::uniform(3, 0.5);
  World<double> world;
  Polygon<double> box;
  box.vertices.resize(2, 4);
  box.vertices << 0.5, 1.5, 1.5, 0.5, 0.6, 0.6, 1.5, 1.5;
  world.add(box);
  Circle<double> disk;
  disk.center << 1.2, 0.2;
  disk.radius = 0.1;
  world.add(disk);
  Segment<double> wall;
  wall.a << -1, 0.7;
  wall.b << 0, 0.9;
  world.add(wall);
  Eigen::Vector3d q(0.3, 0.5, 0.4), qd(0.2, -0.3, 0.5);
  for (bool links : {false, true}) {
    ContactParams<double> p;
    p.radius = 0.05;
    p.links = links;
    Contact<double> dyn(arm, world, p);
    const VecX z = VecX::LinSpaced(dyn.size(), -1e-4, 1e-4);
    dyn.compute(q, qd, z);
    Contact<double, 3> fixed(harness::fixed<3>(arm), world, p);
    fixed.compute(q, qd, z);
    CHECK(fixed.tau() == dyn.tau());
    CHECK(fixed.zd() == dyn.zd());
    CHECK(fixed.potential_energy() == dyn.potential_energy());
    ContactParams<float> pf = cast_params<float>(p);
    Contact<float, 3> single(harness::fixed<3>(arm).cast<float>(), world.cast<float>(), pf);
    single.compute(q.cast<float>(), qd.cast<float>(), z.cast<float>());
    CHECK(harness::rel_err(single.tau().cast<double>(), dyn.tau(), 1.0) < 1e-3);
    Contact<AD1> ad(arm.cast<AD1>(), world.cast<AD1>(), cast_params<AD1>(p));
    ad.compute(harness::constant(q), harness::constant(qd), harness::constant(z));
    CHECK(harness::rel_err(harness::values(ad.tau()), dyn.tau(), 1.0) < 1e-15);
  }
  // an empty world: no pairs, no states, nothing on the arm
  Contact<double> none(arm, World<double>());
  none.compute(q, qd, VecX());
  CHECK(none.size() == 0);
  CHECK(none.roots() == 0);
  CHECK(none.tau().isZero(0));
  CHECK(none.potential_energy() == 0);
}
