/// @file world/clearance.hpp
/// Exact signed distance between the links of the arm (segments, or capsules of radius r) and the obstacles of a
/// World, the closest points, and the gradient of the distance with respect to q (issue 12).
///
/// The signed distance of a link and an obstacle is the signed distance of the origin to the boundary of their
/// Minkowski difference, minus r: their Euclidean distance when they are apart, and minus the penetration depth (the
/// length of the shortest translation of the link that separates them) when they overlap. It is continuous and
/// 1-Lipschitz in the link's position, 0 at contact, and for a circle it is |p - c| - R - r with p the point of
/// the link closest to the centre c. Its gradient is that of a rigid motion of the link: with p the closest point
/// on the link and n the unit normal (the direction in which moving p increases the distance),
/// d(dist)/dq_j = n . (e_z x (p - p_j)) = (p - p_j) x n for every joint j <= k that turns link k, 0 beyond.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "../kinematics.hpp"
#include "obstacles.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Distance between one link and one obstacle, with the closest points.
template <typename Scalar>
struct Proximity {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector
  Scalar distance = Scalar(0);  ///< signed distance [m]: > 0 apart, 0 touching, -(penetration depth) overlapping
  Scalar t = Scalar(0);         ///< where link_point lies along the link: 0 at its first joint, 1 at its end
  Vector2 link_point = Vector2::Zero();      ///< closest point on the link's centre line [m] (on the capsule's
                                             ///< surface: link_point - r normal)
  Vector2 obstacle_point = Vector2::Zero();  ///< closest point on the obstacle's boundary [m]
  Vector2 normal = Vector2::Zero();  ///< unit vector: moving link_point along it increases the distance (from the
                                     ///< obstacle towards link_point when apart, the separating direction when not)
};

namespace detail {
template <typename Scalar>
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector

/// z-component of the planar cross product a x b.
template <typename Scalar>
Scalar cross2(const Vec2<Scalar>& a, const Vec2<Scalar>& b) {
  return a(0) * b(1) - a(1) * b(0);
}

/// x clamped to [0, hi].
template <typename Scalar>
Scalar clamp0(const Scalar& x, const Scalar& hi) {
  return value_of(x) < 0 ? Scalar(0) : value_of(x) > value_of(hi) ? hi : x;
}

/// The closest pair between the segment p0 + t d (t in [0, 1], |d|^2 = dd) and the boundary of a convex obstacle
/// that it does not cross: in the plane one point of such a pair is a vertex, so it is the nearest of the link's
/// ends to every edge and of every vertex to the link. Leaves the squared distance in `best`.
template <typename Scalar>
void nearest_vertex_edge(const Vec2<Scalar>& p0, const Vec2<Scalar>& d, const Scalar& dd, const Convex<Scalar>& c,
                         Proximity<Scalar>& out, Scalar& best) {
  best = Scalar(std::numeric_limits<double>::infinity());
  const long m = c.v.cols();
  const auto keep = [&](const Vec2<Scalar>& p, const Vec2<Scalar>& o, const Scalar& t) {
    const Scalar s = (p - o).squaredNorm();
    if (value_of(s) < value_of(best)) {
      best = s;
      out.link_point = p;
      out.obstacle_point = o;
      out.t = t;
    }
  };
  const Vec2<Scalar> p1 = p0 + d;
  for (int i = 0; i < c.edges; ++i) {  // the link's ends against edge i, along its tangent (-u_y, u_x)
    const Vec2<Scalar> a = c.v.col(i), tangent(-c.u(1, i), c.u(0, i));
    keep(p0, Vec2<Scalar>(a + clamp0(Scalar((p0 - a).dot(tangent)), c.len(i)) * tangent), Scalar(0));
    keep(p1, Vec2<Scalar>(a + clamp0(Scalar((p1 - a).dot(tangent)), c.len(i)) * tangent), Scalar(1));
  }
  for (long j = 0; j < m; ++j) {  // every vertex against the link
    const Scalar t = clamp0(Scalar((c.v.col(j) - p0).dot(d) / dd), Scalar(1));
    keep(Vec2<Scalar>(p0 + t * d), Vec2<Scalar>(c.v.col(j)), t);
  }
}
}  // namespace detail

/// \brief Signed distance between the link from p0 to p1 (a capsule of radius r) and a circle.
///
/// dist = |p - c| - R - r with p the point of the link closest to the centre c (the projection of c clamped to the
/// link), normal (p - c)/|p - c|, obstacle point c + R normal.
/// \param p0, p1 ends of the link [m], p0 != p1; \param disk the circle; \param r capsule radius [m] >= 0
/// \note Where the centre lies on the link (|p - c| = 0) the distance has a kink; the normal returned is then the
///       link's left normal e_z x (p1 - p0)/|p1 - p0|, the one-sided derivative from that side.
template <typename Scalar>
Proximity<Scalar> proximity(const detail::Vec2<Scalar>& p0, const detail::Vec2<Scalar>& p1,
                            const detail::Disk<Scalar>& disk, const Scalar& r) {
  using std::sqrt;
  Proximity<Scalar> out;
  const detail::Vec2<Scalar> d = p1 - p0;
  out.t = detail::clamp0(Scalar((disk.c - p0).dot(d) / d.squaredNorm()), Scalar(1));
  out.link_point = p0 + out.t * d;
  const detail::Vec2<Scalar> w = out.link_point - disk.c;
  const Scalar s = w.squaredNorm();
  if (value_of(s) > 0) {
    const Scalar dist = sqrt(s);
    out.normal = w / dist;
    out.distance = dist - disk.R - r;
  } else {
    out.normal = detail::Vec2<Scalar>(-d(1), d(0)) / d.norm();
    out.distance = -disk.R - r;
  }
  out.obstacle_point = disk.c + disk.R * out.normal;
  return out;
}

/// \brief Signed distance between the link from p0 to p1 (a capsule of radius r) and a convex polygon or a segment.
///
/// First the separating-axis test over the edge normals u_i and the link's two normals +-n_l:
/// gap(u) = min over the link of u . p - max over the obstacle of u . o, sep = max_u gap(u). The two are apart iff
/// sep > 0; then dist is the nearest vertex-edge pair (in the plane one end of a closest pair is a vertex). Otherwise
/// -sep is the penetration depth (the Minkowski difference's facet normals are exactly these axes) and the axis u
/// attaining it is the normal; the closest points are the contact of the link moved by -sep u, the shortest
/// separating translation, mapped back.
/// \param p0, p1 ends of the link [m], p0 != p1; \param c the obstacle (World::convex()); \param r capsule radius [m]
/// \note At exact contact (sep = 0) the normal is the separating axis, the one-sided derivative from the
///       overlapping side. Where two axes tie the first is kept (edges in order, then +n_l, then -n_l).
template <typename Scalar>
Proximity<Scalar> proximity(const detail::Vec2<Scalar>& p0, const detail::Vec2<Scalar>& p1,
                            const detail::Convex<Scalar>& c, const Scalar& r) {
  using std::sqrt;
  using V2 = detail::Vec2<Scalar>;
  Proximity<Scalar> out;
  const V2 d = p1 - p0;
  const Scalar dd = d.squaredNorm();
  const long m = c.v.cols();
  Scalar sep(-std::numeric_limits<double>::infinity());
  V2 axis = V2::Zero();
  for (long i = 0; i < m && value_of(sep) <= 0; ++i) {  // edge axes: the link's deepest end against edge i
    const Scalar a0 = c.u.col(i).dot(p0), a1 = c.u.col(i).dot(p1);
    const Scalar gap = (value_of(a0) < value_of(a1) ? a0 : a1) - c.h(i);
    if (value_of(gap) > value_of(sep)) {
      sep = gap;
      axis = c.u.col(i);
    }
  }
  if (value_of(sep) <= 0) {  // the link's normals: its line against the obstacle's extreme vertices
    const V2 nl = V2(-d(1), d(0)) / sqrt(dd);
    Scalar lo = nl.dot(c.v.col(0)), hi = lo;
    for (long j = 1; j < m; ++j) {
      const Scalar s = nl.dot(c.v.col(j));
      if (value_of(s) < value_of(lo)) lo = s;
      if (value_of(s) > value_of(hi)) hi = s;
    }
    const Scalar base = nl.dot(p0), above = base - hi, below = lo - base;
    if (value_of(above) > value_of(sep)) {
      sep = above;
      axis = nl;
    }
    if (value_of(below) > value_of(sep)) {
      sep = below;
      axis = -nl;
    }
  }
  Scalar best;
  if (value_of(sep) > 0) {  // apart: the nearest vertex-edge pair
    detail::nearest_vertex_edge(p0, d, dd, c, out, best);
    const Scalar dist = sqrt(best);
    out.normal = value_of(dist) > 0 ? V2((out.link_point - out.obstacle_point) / dist) : axis;
    out.distance = dist - r;
  } else {  // overlapping: move the link out by the shortest translation, take the contact, move it back
    const V2 shift = -sep * axis;
    detail::nearest_vertex_edge(V2(p0 + shift), d, dd, c, out, best);
    out.link_point -= shift;
    out.normal = axis;
    out.distance = sep - r;
  }
  return out;
}

/// The clearance of the whole arm: the smallest distance over every link and obstacle, where it is, and its
/// gradient. A workspace sized once from the model; the queries write into it and allocate nothing.
template <typename Scalar, int N = Eigen::Dynamic>
struct Clearance {
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector

  /// The result and workspace sized for `model`.
  explicit Clearance(const Model<Scalar, N>& model) : gradient(Vector::Zero(model.n())) {}

  Scalar distance = Scalar(0);  ///< smallest signed distance [m] (+infinity in an empty world), see the file comment
  int link = -1;                ///< the link it belongs to, 0..n-1 (link k runs from joint k to joint k+1; -1: none)
  int obstacle = -1;            ///< the obstacle, its index in the World (-1: none)
  Scalar t = Scalar(0);         ///< where link_point lies along that link, 0 at its joint, 1 at its end
  Vector2 link_point = Vector2::Zero();      ///< closest point on the link's centre line [m]
  Vector2 obstacle_point = Vector2::Zero();  ///< closest point on the obstacle [m]
  Vector2 normal = Vector2::Zero();          ///< unit normal: d(distance) = normal . d(link_point)
  Vector gradient;                           ///< d distance / dq [m/rad] (dim n)
};

namespace detail {
template <typename Scalar, int N>
void check_clearance_args(const Data<Scalar, N>& data, const Scalar& link_radius, const Clearance<Scalar, N>& out) {
  if (!(value_of(link_radius) >= 0) || !std::isfinite(value_of(link_radius)))
    fail("link_radius", "must be >= 0 and finite, got " + num(value_of(link_radius)));
  if (out.gradient.size() != data.n)
    fail("out", "was built for a model with " + std::to_string(out.gradient.size()) + " joints, not " +
                    std::to_string(data.n));
}

/// A NaN or infinite joint angle would make every comparison false and the arm look clear: refuse it.
template <typename Scalar, int N>
void check_joints(const Data<Scalar, N>& data) {
  for (int i = 0; i <= data.n; ++i)
    if (!std::isfinite(value_of(data.joints(0, i))) || !std::isfinite(value_of(data.joints(1, i))))
      fail("q", "the joint positions are not finite (joint " + std::to_string(i) + "): a NaN or infinite angle?");
}

/// out's gradient from its link, point and normal: (p - p_j) x n for the joints j <= link (eq. in the file comment).
template <typename Scalar, int N>
void clearance_gradient(const Data<Scalar, N>& data, Clearance<Scalar, N>& out) {
  out.gradient.setZero();
  for (int j = 0; j <= out.link; ++j)
    out.gradient(j) = cross2(Vec2<Scalar>(out.link_point - data.joints.col(j)), out.normal);
}

template <typename Scalar, int N>
void keep(const Proximity<Scalar>& p, int link, int obstacle, Clearance<Scalar, N>& out) {
  out.distance = p.distance;
  out.link = link;
  out.obstacle = obstacle;
  out.t = p.t;
  out.link_point = p.link_point;
  out.obstacle_point = p.obstacle_point;
  out.normal = p.normal;
}
}  // namespace detail

/// \brief The clearance of the arm at the joint positions of the last kinematics call (data.joints): the smallest
/// signed distance between any link (a capsule of radius link_radius) and any obstacle, its closest points, and
/// d distance / dq.
///
/// Every link against every obstacle, exactly (see proximity()); a segment or polygon is skipped when the distance
/// to the circle around it already exceeds the best so far. Ties go to the lower link, then the lower obstacle.
/// \param model the arm (n joints); \param data with data.joints from fast_kinematics or kinmodel
/// \param world the obstacles; \param link_radius capsule radius of every link [m] >= 0
/// \param out workspace built for model
/// \return out: distance [m], link, obstacle, t, link_point, obstacle_point, normal, gradient [m/rad] (dim n).
/// \note The gradient is that of the pair attaining the minimum: where two pairs tie, or at a kink of one pair (see
///       proximity()), it is the one-sided derivative of the pair kept. O(n m) for m obstacle vertices in all.
template <typename Scalar, int N>
const Clearance<Scalar, N>& clearance(const Model<Scalar, N>& model, const Data<Scalar, N>& data,
                                      const World<Scalar>& world, const typename Model<Scalar, N>::Scalar& link_radius,
                                      Clearance<Scalar, N>& out) {
  using std::sqrt;
  if (!check(model, data)) detail::fail("data", "was built for a model with " + std::to_string(data.n) + " joints");
  detail::check_clearance_args(data, link_radius, out);
  detail::check_joints(data);
  out.distance = Scalar(std::numeric_limits<double>::infinity());
  out.link = out.obstacle = -1;
  for (int k = 0; k < model.n(); ++k) {
    const detail::Vec2<Scalar> p0 = data.joints.col(k), p1 = data.joints.col(k + 1);
    const auto consider = [&](const Proximity<Scalar>& p, int id) {
      const double a = value_of(p.distance), b = value_of(out.distance);
      if (a < b || (a == b && k == out.link && id < out.obstacle)) detail::keep(p, k, id, out);
    };
    for (const auto& disk : world.disks()) consider(proximity(p0, p1, disk, link_radius), disk.id);
    for (const auto& c : world.convex()) {
      const detail::Vec2<Scalar> d = p1 - p0;  // lower bound: the distance to the circle of radius reach about centre
      const Scalar t = detail::clamp0(Scalar((c.centre - p0).dot(d) / d.squaredNorm()), Scalar(1));
      const Scalar bound = sqrt(Scalar((p0 + t * d - c.centre).squaredNorm())) - c.reach - link_radius;
      if (value_of(bound) > value_of(out.distance)) continue;
      consider(proximity(p0, p1, c, link_radius), c.id);
    }
  }
  if (out.link >= 0) detail::clearance_gradient(data, out);
  else out.gradient.setZero();
  return out;
}

/// \brief The clearance of the arm at q: fast_kinematics(q), then clearance() at the joints it leaves in data.
/// \param q joint angles [rad] (dim n); the other parameters and the result as in clearance(model, data, world, ...).
template <typename Scalar, int N, typename Dq>
const Clearance<Scalar, N>& clearance(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                      const Eigen::MatrixBase<Dq>& q, const World<Scalar>& world,
                                      const typename Model<Scalar, N>::Scalar& link_radius,
                                      Clearance<Scalar, N>& out) {
  fast_kinematics(model, data, q, Data<Scalar, N>::Vector::Zero(model.n()));
  return clearance(model, data, world, link_radius, out);
}

/// \brief The signed distance between one link and one obstacle, at data.joints, with its gradient.
/// \param link 0..n-1 (from joint link to joint link+1); \param obstacle its index in world
/// \return out, filled as by clearance() for this pair alone.
template <typename Scalar, int N>
const Clearance<Scalar, N>& pair_clearance(const Model<Scalar, N>& model, const Data<Scalar, N>& data, int link,
                                           int obstacle, const World<Scalar>& world,
                                           const typename Model<Scalar, N>::Scalar& link_radius,
                                           Clearance<Scalar, N>& out) {
  if (!check(model, data)) detail::fail("data", "was built for a model with " + std::to_string(data.n) + " joints");
  detail::check_clearance_args(data, link_radius, out);
  if (link < 0 || link >= model.n())
    detail::fail("link", "must be in [0, " + std::to_string(model.n() - 1) + "], got " + std::to_string(link));
  detail::check_joints(data);
  const detail::Vec2<Scalar> p0 = data.joints.col(link), p1 = data.joints.col(link + 1);
  if (world.shape(obstacle) == Shape::circle)  // shape() checks the index
    detail::keep(proximity(p0, p1, world.disks()[world.slot(obstacle)], link_radius), link, obstacle, out);
  else
    detail::keep(proximity(p0, p1, world.convex()[world.slot(obstacle)], link_radius), link, obstacle, out);
  detail::clearance_gradient(data, out);
  return out;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
