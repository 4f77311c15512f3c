// Link-obstacle distances, closest points and gradients (world/clearance.hpp) against independent routes
// (geometry_reference.hpp): end-to-segment distances with a separate intersection test, polygons as their edges plus a
// point-in-polygon test, the Minkowski difference as a convex hull for the signed value, dense sampling of both
// shapes, the defining property of the penetration depth; gradients against AutoDiff through the same code and
// central finite differences; fixed N against dynamic N, float against double. Worst errors are printed at exit.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nrplanar/scalar/op_counter.hpp>
#include <nrplanar/world/clearance.hpp>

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

/// Signed distance of the segment [p0, p1] (a capsule of radius r) and the shape, by the reference routes.
double ref_signed(const V2& p0, const V2& p1, const RefShape& s, double r) {
  if (s.shape == Shape::circle) return georef::point_segment(s.c, p0, p1) - s.R - r;
  return georef::signed_distance(p0, p1, s.pts) - r;
}

/// Unsigned distance of the segment and the filled shape by the brief's route (edges, intersection, inside test).
double ref_unsigned(const V2& p0, const V2& p1, const RefShape& s) {
  if (s.shape == Shape::circle) return std::max(0.0, georef::point_segment(s.c, p0, p1) - s.R);
  if (s.shape == Shape::segment) return georef::segment_segment(p0, p1, s.pts[0], s.pts[1]);
  return georef::link_polygon(p0, p1, s.pts);
}

/// A random shape of the given kind about a point drawn from [-extent, extent]^2.
RefShape random_shape(Shape kind, std::mt19937& rng, double extent, double size) {
  std::uniform_real_distribution<double> u(0, 1);
  const V2 c(extent * (2 * u(rng) - 1), extent * (2 * u(rng) - 1));
  RefShape s;
  s.shape = kind;
  if (kind == Shape::circle) {
    s.c = c;
    s.R = size * (0.05 + u(rng));
  } else if (kind == Shape::segment) {
    const double a = 2 * georef::pi * u(rng), len = size * (0.1 + 2 * u(rng));
    s.pts = {c, c + len * V2(std::cos(a), std::sin(a))};
  } else {
    s.pts = georef::random_polygon(rng, 3 + static_cast<int>(6 * u(rng)), c, size, u(rng) < 0.5);
  }
  return s;
}

const Shape kinds[] = {Shape::circle, Shape::segment, Shape::polygon};

/// One trial of the single-pair tests: a shape of kind `trial mod 3` about [-extent, extent]^2 and a link with both
/// ends in [-half, half]^2.
struct Trial {
  Scene s;
  V2 p0, p1;
  Trial(std::mt19937& rng, int trial, double extent, double half) {
    std::uniform_real_distribution<double> u(-half, half);
    s.add(random_shape(kinds[trial % 3], rng, extent, 1.0));
    p0 = V2(u(rng), u(rng));
    p1 = V2(u(rng), u(rng));
  }
};
const char* kind_name(Shape s) { return s == Shape::circle ? "circle" : s == Shape::segment ? "segment" : "polygon"; }

/// The one-obstacle query through the World's prepared data.
Proximity<double> query(const Scene& s, const V2& p0, const V2& p1, double r) {
  const int k = s.world.size() - 1;
  if (s.world.shape(k) == Shape::circle) return proximity(p0, p1, s.world.disks()[s.world.slot(k)], r);
  return proximity(p0, p1, s.world.convex()[s.world.slot(k)], r);
}

/// Distance from x to the boundary of the shape.
double to_boundary(const V2& x, const RefShape& s) {
  if (s.shape == Shape::circle) return std::abs((x - s.c).norm() - s.R);
  return georef::to_boundary(x, s.pts);
}

/// The checks every proximity result must pass against the reference routes; returns the number of failures.
int check_proximity(const Proximity<double>& p, const V2& p0, const V2& p1, const RefShape& s, double r) {
  const std::string kind = kind_name(s.shape);
  int bad = 0;
  const double sd = ref_signed(p0, p1, s, r);
  bad += !within(kind + ": distance vs Minkowski hull / circle formula", std::abs(p.distance - sd), 1e-12);
  bad += !within(kind + ": max(distance, 0) vs edges + intersection + inside test",
                 std::abs(std::max(p.distance + r, 0.0) - ref_unsigned(p0, p1, s)), 1e-12);
  bad += !within("closest point on the link", georef::point_segment(p.link_point, p0, p1), 1e-12);
  bad += !within("link point = p0 + t (p1 - p0)", (p.link_point - (p0 + p.t * (p1 - p0))).norm(), 1e-12);
  bad += !(p.t >= 0 && p.t <= 1);
  bad += !within(kind + ": closest point on the obstacle's boundary", to_boundary(p.obstacle_point, s), 1e-12);
  bad += !within(kind + ": |link point - obstacle point| = |distance + r|",
                 std::abs((p.link_point - p.obstacle_point).norm() - std::abs(p.distance + r)), 1e-12);
  bad += !within("normal has unit length", std::abs(p.normal.norm() - 1), 1e-14);
  // the normal points the way the distance grows: from the obstacle point to the link point when apart, the other
  // way when overlapping (the shortest separating translation is -(distance + r) normal)
  const V2 expected = (p.link_point - p.obstacle_point) * (p.distance + r > 0 ? 1 : -1);
  if (std::abs(p.distance + r) > 1e-9)
    bad += !within(kind + ": normal along the closest points", (expected.normalized() - p.normal).norm(), 1e-9);
  return bad;
}

Polygon<double> ccw_polygon() {
  Polygon<double> p;
  p.vertices.resize(2, 4);
  p.vertices << 0.3, 1.2, 0.9, 0.2,  //
      0.2, 0.4, 1.1, 0.8;
  return p;
}

}  // namespace

TEST_CASE("proximity of random links and shapes against the exact reference routes") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  int apart = 0, overlapping = 0, failures = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    const Trial t(rng, trial, 1.5, 2.0);
    const Scene& s = t.s;
    const V2 &p0 = t.p0, &p1 = t.p1;
    const double r = trial % 4 == 0 ? 0.3 * u(rng) : 0.0;
    const Proximity<double> p = query(s, p0, p1, r);
    const int bad = check_proximity(p, p0, p1, s.ref[0], r);
    if (bad) UNSCOPED_INFO("trial " << trial << " kind " << kind_name(s.ref[0].shape) << ": " << bad << " checks failed");
    failures += bad;
    (p.distance + r > 0 ? apart : overlapping) += 1;
  }
  CHECK(failures == 0);
  CHECK(apart > 5000);
  CHECK(overlapping > 5000);
}

TEST_CASE("closed cases: crossing, inside, parallel, touching, collinear, through a centre") {
  const V2 o(0, 0), x2(2, 0);
  Scene box;  // [0.5, 1.5] x [-0.2, 0.1], clockwise: World turns it round
  box.add({Shape::polygon, V2::Zero(), 0, {V2(0.5, -0.2), V2(0.5, 0.1), V2(1.5, 0.1), V2(1.5, -0.2)}});
  SECTION("a link through a box, parallel to its edges: pushed out upwards by 0.1") {
    const Proximity<double> p = query(box, o, x2, 0.0);
    CHECK(p.distance == Approx(-0.1).margin(1e-15));
    CHECK((p.normal - V2(0, 1)).norm() < 1e-15);
    CHECK(p.link_point.y() == Approx(0).margin(1e-15));
    CHECK(p.obstacle_point.y() == Approx(0.1).margin(1e-15));
    CHECK((p.obstacle_point.x() >= 0.5 && p.obstacle_point.x() <= 1.5));  // on the edge, not on its line
    CHECK(check_proximity(p, o, x2, box.ref[0], 0.0) == 0);
  }
  SECTION("a link inside the box") {
    const V2 a(0.6, 0), b(1.4, 0);
    const Proximity<double> p = query(box, a, b, 0.05);
    CHECK(p.distance == Approx(-0.15).margin(1e-15));
    CHECK(check_proximity(p, a, b, box.ref[0], 0.05) == 0);
  }
  SECTION("a wall across the link: the shortest escape lifts the link onto the wall's upper end") {
    Scene s;
    s.add({Shape::segment, V2::Zero(), 0, {V2(1, -1), V2(1, 0.5)}});
    const Proximity<double> p = query(s, o, x2, 0.0);
    CHECK(p.distance == Approx(-0.5).margin(1e-15));
    CHECK((p.normal - V2(0, 1)).norm() < 1e-15);
    CHECK((p.link_point - V2(1, 0)).norm() < 1e-15);
    CHECK((p.obstacle_point - V2(1, 0.5)).norm() < 1e-15);
  }
  SECTION("a wall touching the link (T): 0, normal away from the wall") {
    Scene s;
    s.add({Shape::segment, V2::Zero(), 0, {V2(1, 0), V2(1, 1)}});
    const Proximity<double> p = query(s, o, x2, 0.0);
    CHECK(p.distance == 0);
    CHECK((p.normal - V2(0, -1)).norm() < 1e-15);
  }
  SECTION("a wall on the link's line, overlapping it") {
    Scene s;
    s.add({Shape::segment, V2::Zero(), 0, {V2(1, 0), V2(3, 0)}});
    CHECK(query(s, o, x2, 0.0).distance == 0);
  }
  SECTION("a circle whose centre is on the link: the left normal") {
    Scene s;
    s.add({Shape::circle, V2(1, 0), 0.3, {}});
    const Proximity<double> p = query(s, o, x2, 0.1);
    CHECK(p.distance == Approx(-0.4).margin(1e-15));
    CHECK((p.normal - V2(0, 1)).norm() < 1e-15);
    CHECK((p.obstacle_point - V2(1, 0.3)).norm() < 1e-15);
  }
  SECTION("a vertex nearest to a link end") {
    Scene s;
    s.add({Shape::polygon, V2::Zero(), 0, {V2(3, 1), V2(4, 1), V2(4, 2)}});
    const Proximity<double> p = query(s, o, x2, 0.0);
    CHECK(p.distance == Approx(std::sqrt(2.0)).epsilon(1e-15));
    CHECK((p.obstacle_point - V2(3, 1)).norm() < 1e-15);
    CHECK(p.t == 1);
  }
}

TEST_CASE("dense sampling of both shapes bounds the distance of separated pairs") {
  std::mt19937 rng(13);
  int tested = 0;
  for (int trial = 0; tested < 150; ++trial) {
    const Trial t(rng, trial, 1.5, 2.0);
    const RefShape& ref = t.s.ref[0];
    const V2 &p0 = t.p0, &p1 = t.p1;
    const double d = query(t.s, p0, p1, 0.0).distance;
    if (d <= 0) continue;
    ++tested;
    const int K = 1000;
    std::vector<V2> link(K), obstacle;
    for (int i = 0; i < K; ++i) link[i] = p0 + (double(i) / (K - 1)) * (p1 - p0);
    double spacing_obstacle = 0;
    if (ref.shape == Shape::circle) {
      for (int i = 0; i < K; ++i) obstacle.push_back(ref.c + ref.R * V2(std::cos(2 * georef::pi * i / K), std::sin(2 * georef::pi * i / K)));
      spacing_obstacle = 2 * georef::pi * ref.R / K;
    } else {
      const std::size_t m = ref.shape == Shape::segment ? 1 : ref.pts.size();
      for (std::size_t e = 0; e < m; ++e) {
        const V2 a = ref.pts[e], b = ref.pts[(e + 1) % ref.pts.size()];
        const int k = K / int(m);
        for (int i = 0; i <= k; ++i) obstacle.push_back(a + (double(i) / k) * (b - a));
        spacing_obstacle = std::max(spacing_obstacle, (b - a).norm() / k);
      }
    }
    double sampled = std::numeric_limits<double>::infinity();
    for (const V2& a : link)
      for (const V2& b : obstacle) sampled = std::min(sampled, (a - b).norm());
    const double resolution = 0.5 * ((p1 - p0).norm() / (K - 1) + spacing_obstacle);
    INFO("trial " << trial << " " << kind_name(ref.shape) << " d " << d << " sampled " << sampled);
    CHECK(sampled >= d - 1e-12);  // no sample pair is closer than the exact distance
    CHECK(sampled <= d + resolution);
    within("sampled minus exact distance, over the resolution", (sampled - d) / resolution, 1.0);
  }
}

TEST_CASE("penetration depth: the shortest translation that separates (reference intersection test)") {
  std::mt19937 rng(14);
  int tested = 0;
  for (int trial = 0; tested < 300; ++trial) {
    const Trial t(rng, trial, 1.0, 1.5);
    const RefShape& ref = t.s.ref[0];
    const V2 &p0 = t.p0, &p1 = t.p1;
    const Proximity<double> p = query(t.s, p0, p1, 0.0);
    if (p.distance >= -1e-6) continue;
    ++tested;
    const double depth = -p.distance, eps = 1e-9;
    INFO("trial " << trial << " " << kind_name(ref.shape) << " depth " << depth);
    // moved by a bit more than the depth along the normal, the link is free
    CHECK(ref_unsigned(p0 + (depth + eps) * p.normal, p1 + (depth + eps) * p.normal, ref) > 0);
    // moved by a bit less than the depth in any of 720 directions, it still overlaps
    int still = 0;
    for (int k = 0; k < 720; ++k) {
      const V2 dir(std::cos(2 * georef::pi * k / 720), std::sin(2 * georef::pi * k / 720));
      still += ref_unsigned(p0 + (depth - eps) * dir, p1 + (depth - eps) * dir, ref) == 0;
    }
    CHECK(still == 720);
  }
}

namespace {

/// A random world of `count` obstacles, two kinds in turn, inside the reach of an arm of total length reach.
Scene random_scene(std::mt19937& rng, int count, double reach) {
  Scene s;
  for (int k = 0; k < count; ++k) s.add(random_shape(kinds[k % 3], rng, 0.8 * reach, 0.15 * reach + 0.1));
  return s;
}

/// The smallest reference signed distance over every link and obstacle, at the reference joint positions.
double ref_clearance(const Modeld& model, const VecX& q, const Scene& s, double r) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < model.n(); ++k) {
    const V2 p0 = harness::joint<double>(model, q, k), p1 = harness::joint<double>(model, q, k + 1);
    for (const RefShape& shape : s.ref) best = std::min(best, ref_signed(p0, p1, shape, r));
  }
  return best;
}

/// The distance of one link-obstacle pair (or of the whole arm: link < 0) on AutoDiff along dir: value and
/// directional derivative.
AD1 ad_distance(const Modeld& model, const VecX& q, const VecX& dir, const World<AD1>& world, double r, int link,
                int obstacle) {
  const auto amodel = model.cast<AD1>();
  Data<AD1> data(amodel);
  Clearance<AD1> out(amodel);
  if (link < 0) return clearance(amodel, data, harness::along(q, dir), world, AD1(r), out).distance;
  fast_kinematics(amodel, data, harness::along(q, dir), harness::constant(VecX::Zero(q.size())));
  return pair_clearance(amodel, data, link, obstacle, world, AD1(r), out).distance;
}

}  // namespace

TEST_CASE("the whole arm: the smallest distance, its pair, and gradients against AutoDiff and finite differences") {
  std::mt19937 rng(15);
  int fd_checked = 0, apart = 0, overlapping = 0;
  for (int n : {1, 2, 3, 5, 8, 20}) {
    for (int trial = 0; trial < (n > 8 ? 10 : 40); ++trial) {
      const Modeld model = harness::random_model(n, rng, false);
      const Scene s = random_scene(rng, 6, model.L().sum());
      const World<AD1> aworld = s.world.cast<AD1>();
      const VecX q = harness::random_vector(n, rng, 3.1);
      const double r = trial % 2 ? 0.05 : 0.0;
      Data<double> data(model);
      Clearance<double> c(model);
      clearance(model, data, q, s.world, r, c);
      (c.distance > 0 ? apart : overlapping) += 1;
      INFO("n " << n << " trial " << trial << " link " << c.link << " obstacle " << c.obstacle << " d " << c.distance);
      CHECK(within("arm: clearance vs reference minimum over all pairs", std::abs(c.distance - ref_clearance(model, q, s, r)), 1e-12));
      const V2 p0 = harness::joint<double>(model, q, c.link), p1 = harness::joint<double>(model, q, c.link + 1);
      CHECK(within("arm: the reported pair attains it", std::abs(ref_signed(p0, p1, s.ref[c.obstacle], r) - c.distance), 1e-12));
      Proximity<double> as_pair;
      as_pair.distance = c.distance;
      as_pair.t = c.t;
      as_pair.link_point = c.link_point;
      as_pair.obstacle_point = c.obstacle_point;
      as_pair.normal = c.normal;
      CHECK(check_proximity(as_pair, p0, p1, s.ref[c.obstacle], r) == 0);

      // every pair's gradient against AutoDiff through the same code, one direction at a time
      Clearance<double> pc(model);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < s.world.size(); ++j) {
          pair_clearance(model, data, k, j, s.world, r, pc);
          for (int i = 0; i < n; ++i) {
            const AD1 a = ad_distance(model, q, VecX::Unit(n, i), aworld, r, k, j);
            // double's link angles take the vectorised sin and cos of sincos.hpp (within 2 ulp of libm), AutoDiff libm's
            CHECK(within("pair: distance on AutoDiff vs double", std::abs(a.value() - pc.distance), 1e-14));
            CHECK(within(std::string("pair gradient vs AutoDiff, ") + kind_name(s.world.shape(j)),
                         std::abs(a.derivatives()(0) - pc.gradient(i)) / (1 + std::abs(pc.gradient(i))), 1e-12));
          }
        }
      // the arm's gradient against AutoDiff and against central differences of the reference minimum
      for (int i = 0; i < n; ++i) {
        const AD1 a = ad_distance(model, q, VecX::Unit(n, i), aworld, r, -1, -1);
        CHECK(within("arm gradient vs AutoDiff", std::abs(a.derivatives()(0) - c.gradient(i)) / (1 + std::abs(c.gradient(i))), 1e-12));
      }
      const double h = 1e-6;
      for (int i = 0; i < n; ++i) {
        VecX qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        const double fd = (ref_clearance(model, qp, s, r) - ref_clearance(model, qm, s, r)) / (2 * h);
        CHECK(within("arm gradient vs central differences of the reference", std::abs(fd - c.gradient(i)) / (1 + std::abs(fd)), 1e-6));
        ++fd_checked;
      }
    }
  }
  CHECK(fd_checked > 500);
  CHECK(apart > 30);  // both regimes are exercised at the arm's minimum
  CHECK(overlapping > 30);
}

TEST_CASE("the gradient at a kink is the one-sided derivative documented: a centre on the link") {
  const Modeld model = Modeld::uniform(1, 2.0);
  Scene s;
  s.add({Shape::circle, V2(1, 0), 0.3, {}});
  Data<double> data(model);
  Clearance<double> c(model);
  const VecX q = VecX::Zero(1);
  clearance(model, data, q, s.world, 0.0, c);
  CHECK(c.distance == Approx(-0.3).margin(1e-15));
  CHECK(c.gradient(0) == Approx(1.0).epsilon(1e-15));  // the left normal: the derivative as q grows from 0
  const double h = 1e-7;
  CHECK((ref_clearance(model, VecX::Constant(1, h), s, 0.0) - c.distance) / h == Approx(c.gradient(0)).epsilon(1e-6));
}

TEST_CASE("pair_clearance agrees with the whole-arm query at its minimum; the from-joints overload") {
  std::mt19937 rng(16);
  const Modeld model = harness::random_model(6, rng, false);
  const Scene s = random_scene(rng, 9, model.L().sum());
  Data<double> data(model);
  Clearance<double> c(model), again(model), pc(model);
  for (int trial = 0; trial < 50; ++trial) {
    const VecX q = harness::random_vector(6, rng, 3.1);
    clearance(model, data, q, s.world, 0.02, c);
    clearance(model, data, s.world, 0.02, again);  // data.joints are from the call above
    CHECK(again.distance == c.distance);
    CHECK(again.gradient == c.gradient);
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < s.world.size(); ++j) best = std::min(best, pair_clearance(model, data, k, j, s.world, 0.02, pc).distance);
    CHECK(best == c.distance);
    pair_clearance(model, data, c.link, c.obstacle, s.world, 0.02, pc);
    CHECK(pc.distance == c.distance);
    CHECK(pc.gradient == c.gradient);
    CHECK(pc.link_point == c.link_point);
  }
}

TEST_CASE("a polygon given either way round gives the same clearance") {
  const Modeld model = Modeld::uniform(4, 0.5);
  World<double> ccw, cw;
  const Polygon<double> p = ccw_polygon();
  Polygon<double> reversed;
  reversed.vertices = p.vertices.rowwise().reverse();
  ccw.add(p);
  cw.add(reversed);
  Data<double> data(model);
  Clearance<double> a(model), b(model);
  for (double q0 : {-1.0, 0.0, 0.4, 0.9, 2.0}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(4, 0.3) + Eigen::VectorXd::Unit(4, 0) * q0;
    clearance(model, data, q, ccw, 0.01, a);
    clearance(model, data, q, cw, 0.01, b);
    CHECK(a.distance == Approx(b.distance).margin(1e-15));
    CHECK((a.gradient - b.gradient).norm() < 1e-14);
  }
}

TEST_CASE("an empty world is infinitely far") {
  const Modeld model = Modeld::uniform(3);
  Data<double> data(model);
  Clearance<double> c(model);
  clearance(model, data, VecX::Constant(3, 0.3), World<double>(), 0.0, c);
  CHECK(std::isinf(c.distance));
  CHECK(c.link == -1);
  CHECK(c.obstacle == -1);
  CHECK(c.gradient.isZero());
}

TEST_CASE("bad arguments: the error names the argument") {
  const Modeld model = Modeld::uniform(3);
  Data<double> data(model);
  Clearance<double> c(model);
  Scene s;
  s.add({Shape::circle, V2(1, 1), 0.3, {}});
  const VecX q = VecX::Constant(3, 0.2);
  const auto field = [&](auto&& call) {
    try {
      call();
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  CHECK(field([&] { clearance(model, data, q, s.world, -0.1, c); }) == "link_radius");
  CHECK(field([&] { clearance(model, data, q, s.world, std::nan(""), c); }) == "link_radius");
  CHECK(field([&] { clearance(model, data, VecX::Constant(3, std::nan("")), s.world, 0.0, c); }) == "q");
  CHECK(field([&] { clearance(model, data, VecX::Zero(4), s.world, 0.0, c); }) == "q");
  Clearance<double> other(Modeld::uniform(4));
  CHECK(field([&] { clearance(model, data, q, s.world, 0.0, other); }) == "out");
  CHECK(field([&] { pair_clearance(model, data, 3, 0, s.world, 0.0, c); }) == "link");
  CHECK(field([&] { pair_clearance(model, data, 0, 1, s.world, 0.0, c); }) == "obstacle");
}

template <int K>
void check_fixed(std::mt19937& rng) {
  const Modeld model = harness::random_model(K, rng, false);
  const auto fmodel = harness::fixed<K>(model);
  const Scene s = random_scene(rng, 9, model.L().sum());
  Data<double> data(model);
  Data<double, K> fdata(fmodel);
  Clearance<double> c(model);
  Clearance<double, K> fc(fmodel);
  for (int trial = 0; trial < 100; ++trial) {
    const VecX q = harness::random_vector(K, rng, 3.1);
    const Eigen::Matrix<double, K, 1> fq = q;
    clearance(model, data, q, s.world, 0.03, c);
    clearance(fmodel, fdata, fq, s.world, 0.03, fc);
    INFO("N = " << K);
    CHECK(fc.distance == c.distance);
    CHECK(fc.link == c.link);
    CHECK(fc.obstacle == c.obstacle);
    CHECK(fc.link_point == c.link_point);
    CHECK(fc.obstacle_point == c.obstacle_point);
    CHECK(VecX(fc.gradient) == c.gradient);
  }
}

TEST_CASE("fixed N gives the same numbers as dynamic N") {
  std::mt19937 rng(17);
  check_fixed<1>(rng);
  check_fixed<3>(rng);
  check_fixed<7>(rng);
  check_fixed<20>(rng);
}

TEST_CASE("float: the same distances and gradients to float precision") {
  std::mt19937 rng(18);
  int same_pair = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Modeld model = harness::random_model(5, rng, false);
    const Scene s = random_scene(rng, 6, model.L().sum());
    const auto fmodel = model.cast<float>();
    const World<float> fworld = s.world.cast<float>();
    const VecX q = harness::random_vector(5, rng, 3.1);
    Data<double> data(model);
    Data<float> fdata(fmodel);
    Clearance<double> c(model);
    Clearance<float> fc(fmodel);
    clearance(model, data, q, s.world, 0.05, c);
    clearance(fmodel, fdata, Eigen::VectorXf(q.cast<float>()), fworld, 0.05f, fc);
    CHECK(within("float vs double distance", std::abs(fc.distance - c.distance), 1e-5));
    if (fc.link == c.link && fc.obstacle == c.obstacle) {
      ++same_pair;
      CHECK(within("float vs double gradient (same pair)", (fc.gradient.cast<double>() - c.gradient).cwiseAbs().maxCoeff(), 1e-4));
    }
  }
  CHECK(same_pair > 190);
}

TEST_CASE("the operation-counting scalar runs the same query: the same numbers, and the cost of one") {
  using C = OpCounter;
  std::mt19937 rng(19);
  const Modeld model = harness::random_model(20, rng, false);
  const Scene s = random_scene(rng, 10, model.L().sum());
  const VecX q = harness::random_vector(20, rng, 3.1);
  Data<double> data(model);
  Clearance<double> c(model);
  clearance(model, data, q, s.world, 0.05, c);
  const auto cmodel = model.cast<C>();
  const World<C> cworld = s.world.cast<C>();
  Data<C> cdata(cmodel);
  Clearance<C> cc(cmodel);
  const Eigen::Matrix<C, Eigen::Dynamic, 1> cq = q.cast<C>();
  OpCounts::reset();
  clearance(cmodel, cdata, cq, cworld, C(0.05), cc);
  const OpCounts ops = OpCounts::snapshot();
  // the same arithmetic, except that double takes the vectorised sin and cos of sincos.hpp (within 2 ulp of libm)
  CHECK(std::abs(cc.distance.value() - c.distance) <= 1e-14);
  CHECK(cc.link == c.link);
  CHECK(cc.obstacle == c.obstacle);
  for (int i = 0; i < 20; ++i) CHECK(std::abs(cc.gradient(i).value() - c.gradient(i)) <= 1e-14 * (1 + std::abs(c.gradient(i))));
  CHECK(ops.sin == 20);  // the kinematics: one sin and cos per joint
  std::cout << "clearance of a 20-link arm against 10 obstacles: " << ops << "\n";
}
