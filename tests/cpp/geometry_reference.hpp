// Independent reference routes for the clearance tests, written from the definitions and sharing no code with
// include/nrplanar/world: distances from the perpendicular foot, segment intersection by Cramer's rule, a crossing-
// number point-in-polygon test, the Minkowski difference of two point sets as a convex hull (monotone chain) for the
// signed distance, and random convex shapes.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace georef {

using V2 = Eigen::Vector2d;
using Pts = std::vector<V2>;
constexpr double pi = 3.14159265358979323846;

inline double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Distance from x to the segment [a, b]: the perpendicular |cross| / |b - a| when the foot of the perpendicular falls
/// between a and b, the nearer end otherwise.
inline double point_segment(const V2& x, const V2& a, const V2& b) {
  const V2 d = b - a;
  const double along = (x - a).dot(d);
  if (along <= 0) return (x - a).norm();
  if (along >= d.squaredNorm()) return (x - b).norm();
  return std::abs(cross(d, x - a)) / d.norm();
}

/// True when the segments [p, p + r] and [q, q + s] share a point: p + t r = q + u s solved by Cramer's rule with
/// t, u in [0, 1]; parallel segments share a point only when collinear with overlapping projections.
inline bool segments_intersect(const V2& p, const V2& p2, const V2& q, const V2& q2) {
  const V2 r = p2 - p, s = q2 - q, qp = q - p;
  const double den = cross(r, s);
  const double scale = r.norm() * s.norm();
  if (std::abs(den) > 1e-14 * scale) {
    const double t = cross(qp, s) / den, u = cross(qp, r) / den;
    return t >= 0 && t <= 1 && u >= 0 && u <= 1;
  }
  if (std::abs(cross(qp, r)) > 1e-14 * std::max(1.0, r.norm() * qp.norm())) return false;  // parallel, apart
  const double rr = r.squaredNorm(), t0 = qp.dot(r) / rr, t1 = (q2 - p).dot(r) / rr;
  return std::max(t0, t1) >= 0 && std::min(t0, t1) <= 1;
}

/// Segment-segment distance: 0 when they intersect, else the smallest of the four end-to-segment distances.
inline double segment_segment(const V2& p0, const V2& p1, const V2& a, const V2& b) {
  if (segments_intersect(p0, p1, a, b)) return 0;
  return std::min({point_segment(p0, a, b), point_segment(p1, a, b), point_segment(a, p0, p1), point_segment(b, p0, p1)});
}

/// Crossing-number test: is x inside the closed polygon (any orientation, boundary counted as inside)?
inline bool inside_polygon(const V2& x, const Pts& v) {
  const std::size_t m = v.size();
  for (std::size_t i = 0; i < m; ++i)
    if (point_segment(x, v[i], v[(i + 1) % m]) == 0) return true;
  bool in = false;
  for (std::size_t i = 0, j = m - 1; i < m; j = i++)
    if ((v[i].y() > x.y()) != (v[j].y() > x.y()) &&
        x.x() < (v[j].x() - v[i].x()) * (x.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x())
      in = !in;
  return in;
}

/// Unsigned distance between the segment [p0, p1] and the filled convex polygon v, from its edges: 0 if an end lies
/// inside, else the smallest segment-segment distance to an edge.
inline double link_polygon(const V2& p0, const V2& p1, const Pts& v) {
  if (inside_polygon(p0, v) || inside_polygon(p1, v)) return 0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) d = std::min(d, segment_segment(p0, p1, v[i], v[(i + 1) % v.size()]));
  return d;
}

/// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
inline Pts hull(Pts p) {
  std::sort(p.begin(), p.end(), [](const V2& a, const V2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  Pts h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

/// Signed distance between the segment [p0, p1] and the convex hull of `shape` (a polygon's vertices, or a wall's two
/// ends), by definition: the signed distance of the origin to the Minkowski difference {o - p}, the hull of the
/// differences of the vertices; + outside (the distance between the sets), - inside (the shortest separating
/// translation).
inline double signed_distance(const V2& p0, const V2& p1, const Pts& shape) {
  Pts diff;
  for (const V2& o : shape) {
    diff.push_back(o - p0);
    diff.push_back(o - p1);
  }
  const Pts h = hull(diff);
  const V2 origin = V2::Zero();
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i) d = std::min(d, point_segment(origin, h[i], h[(i + 1) % h.size()]));
  bool inside = h.size() >= 3;
  for (std::size_t i = 0; i < h.size() && inside; ++i) inside = cross(h[(i + 1) % h.size()] - h[i], origin - h[i]) > 0;
  return inside ? -d : d;
}

/// Distance from the point x to the boundary of the polygon or wall `shape` (for checking closest points).
inline double to_boundary(const V2& x, const Pts& shape) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < shape.size(); ++i) d = std::min(d, point_segment(x, shape[i], shape[(i + 1) % shape.size()]));
  return d;
}

/// A random convex polygon: m points at sorted random angles on an ellipse with random axes, rotated, placed at c;
/// clockwise when `clockwise`.
inline Pts random_polygon(std::mt19937& rng, int m, const V2& c, double size, bool clockwise) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> angle(m);
  for (;;) {
    for (double& a : angle) a = 2 * pi * u(rng);
    std::sort(angle.begin(), angle.end());
    double gap = 2 * pi - angle.back() + angle.front();  // keep corners apart so the polygon is far from degenerate
    for (int i = 1; i < m; ++i) gap = std::min(gap, angle[i] - angle[i - 1]);
    if (gap > 0.2 / m) break;
  }
  const double ax = size * (0.3 + u(rng)), ay = size * (0.3 + u(rng)), rot = 2 * pi * u(rng);
  Pts v;
  for (int i = 0; i < m; ++i) {
    const V2 e(ax * std::cos(angle[i]), ay * std::sin(angle[i]));
    v.push_back(c + V2(std::cos(rot) * e.x() - std::sin(rot) * e.y(), std::sin(rot) * e.x() + std::cos(rot) * e.y()));
  }
  if (clockwise) std::reverse(v.begin(), v.end());
  return v;
}

/// The points as the columns of a 2 x m matrix.
inline Eigen::Matrix2Xd columns(const Pts& v) {
  Eigen::Matrix2Xd m(2, v.size());
  for (std::size_t i = 0; i < v.size(); ++i) m.col(i) = v[i];
  return m;
}

}  // namespace georef
