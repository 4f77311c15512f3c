/// @file world/point_proximity.hpp
/// Signed distance between a point (the centre of a ball) and an obstacle, with the closest boundary point and the
/// normal: the point-sized counterpart of the link queries of clearance.hpp, in the same Proximity record.
///
/// The signed distance of a point x to a convex obstacle is its Euclidean distance to the boundary, negative
/// inside; it is 1-Lipschitz, and continuously differentiable outside with gradient the unit normal
/// n = (x - o)/|x - o| (o the closest boundary point), so a ball of radius r whose centre stays outside touches
/// with a depth and normal that move continuously. Inside a polygon the distance is -min_i (h_i - u_i . x) and the
/// normal is the nearest edge's u_i: it jumps where two edges are equally near (the polygon's medial axis). A wall
/// (segment) has no inside: the distance is >= 0 and its normal flips when x crosses the wall.
#pragma once

#include <nrplanar/abi.hpp>

#include "clearance.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief Signed distance between the point x and a circle: |x - c| - R, normal (x - c)/|x - c|.
/// \param x the point [m]; \param disk the circle (World::disks())
/// \return distance [m] (< 0 inside), link_point = x, obstacle_point c + R normal, normal, t = 1.
/// \note At x = c the normal is +x, by convention (the distance has its kink there).
template <typename Scalar>
Proximity<Scalar> proximity(const detail::Vec2<Scalar>& x, const detail::Disk<Scalar>& disk) {
  using std::sqrt;
  Proximity<Scalar> out;
  out.t = Scalar(1);
  out.link_point = x;
  const detail::Vec2<Scalar> w = x - disk.c;
  const Scalar s = w.squaredNorm();
  if (value_of(s) > 0) {
    const Scalar dist = sqrt(s);
    out.normal = w / dist;
    out.distance = dist - disk.R;
  } else {
    out.normal = detail::Vec2<Scalar>(Scalar(1), Scalar(0));
    out.distance = -disk.R;
  }
  out.obstacle_point = disk.c + disk.R * out.normal;
  return out;
}

/// \brief Signed distance between the point x and a convex polygon or a wall (World::convex()).
///
/// sep = max_i (u_i . x - h_i) over the edges; sep > 0 (outside): the nearest of the edges' closest points, normal
/// from it to x; sep <= 0 (inside a polygon, or on it): distance sep, normal the u_i attaining it, obstacle point
/// x - sep u_i on that edge. A wall is its one segment: distance >= 0, and exactly on the wall the normal is the
/// segment's left normal (the one-sided derivative from that side).
/// \return distance [m], link_point = x, obstacle_point on the boundary, normal (unit), t = 1.
template <typename Scalar>
Proximity<Scalar> proximity(const detail::Vec2<Scalar>& x, const detail::Convex<Scalar>& c) {
  using std::sqrt;
  using V2 = detail::Vec2<Scalar>;
  Proximity<Scalar> out;
  out.t = Scalar(1);
  out.link_point = x;
  Scalar sep(-std::numeric_limits<double>::infinity());
  V2 axis = c.u.col(0);
  if (c.edges > 1)  // a polygon is the intersection of its edges' half-planes; a wall's two "edges" span a line
    for (long i = 0; i < c.v.cols(); ++i) {
      const Scalar g = c.u.col(i).dot(x) - c.h(i);
      if (value_of(g) > value_of(sep)) {
        sep = g;
        axis = c.u.col(i);
      }
    }
  if (c.edges > 1 && value_of(sep) <= 0) {
    out.distance = sep;
    out.normal = axis;
    out.obstacle_point = x - sep * axis;
    return out;
  }
  Scalar best(std::numeric_limits<double>::infinity());
  for (int i = 0; i < c.edges; ++i) {  // outside: the nearest point of every edge, along its tangent (-u_y, u_x)
    const V2 a = c.v.col(i), tangent(-c.u(1, i), c.u(0, i));
    const V2 o = a + detail::clamp0(Scalar((x - a).dot(tangent)), c.len(i)) * tangent;
    const Scalar s = (x - o).squaredNorm();
    if (value_of(s) < value_of(best)) {
      best = s;
      out.obstacle_point = o;
    }
  }
  out.distance = sqrt(best);
  out.normal = value_of(best) > 0 ? V2((x - out.obstacle_point) / out.distance) : axis;
  return out;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
