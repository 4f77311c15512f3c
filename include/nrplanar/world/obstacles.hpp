/// @file world/obstacles.hpp
/// Obstacles in the task plane (issue 12): circles, line segments (walls) and convex polygons, each a catalog kind,
/// and World, one container for a mix of them with everything the clearance queries need precomputed.
#pragma once

#include <nrplanar/abi.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "../catalog.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// NaN in any scalar: the value of a required point or number that was not given, so that catalog::check names it.
template <typename Scalar>
Scalar not_given() {
  return Scalar(std::numeric_limits<double>::quiet_NaN());
}

/// "(0.5, -1)" for messages.
inline std::string point_text(double x, double y) { return "(" + num(x) + ", " + num(y) + ")"; }

/// Two points closer than 1e-12 of the larger coordinate magnitude (at least 1 m) count as one.
inline bool same_point(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  return (a - b).norm() <= 1e-12 * scale;
}

template <typename D>
Eigen::Vector2d value_of2(const Eigen::MatrixBase<D>& p) {
  return Eigen::Vector2d(value_of(p(0)), value_of(p(1)));
}
}  // namespace detail

/// The kind of an obstacle in a World.
enum class Shape { circle, segment, polygon };

/// A disk: every point closer than `radius` to `center`.
template <typename Scalar = double>
struct Circle {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"circle", "Circle", "A disk of radius radius about center."};
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector
  Vector2 center = Vector2::Constant(detail::not_given<Scalar>());  ///< [m]
  Scalar radius = detail::not_given<Scalar>();                      ///< [m] > 0

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(center, "m", "centre of the disk", catalog::any(), catalog::required),
        NRPLANAR_FIELD(radius, "m", "radius of the disk", catalog::positive(), catalog::required));
  }
};

/// A wall: the line segment from a to b, of zero thickness.
template <typename Scalar = double>
struct Segment {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"segment", "Segment", "A wall: the line segment from a to b (a != b)."};
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector
  Vector2 a = Vector2::Constant(detail::not_given<Scalar>());  ///< first end [m]
  Vector2 b = Vector2::Constant(detail::not_given<Scalar>());  ///< second end [m]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(a, "m", "first end of the wall", catalog::any(), catalog::required),
                           NRPLANAR_FIELD(b, "m", "second end of the wall", catalog::any(), catalog::required));
  }
  /// The rule between the fields: the ends differ (ParameterError on b otherwise).
  void check(long /*n*/) const {
    const Eigen::Vector2d va = detail::value_of2(a), vb = detail::value_of2(b);
    if (detail::same_point(va, vb))
      detail::fail("b", "must differ from a = " + detail::point_text(va(0), va(1)) + " (a wall needs a length)");
  }
};

/// A convex polygon, its vertices in order around the boundary, either orientation (World stores them
/// counter-clockwise).
template <typename Scalar = double>
struct Polygon {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"polygon", "Polygon",
                                      "A convex polygon through vertices (2 x m, m >= 3), in order around it."};
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;  ///< planar points, one per column [m]
  Points vertices;  ///< one vertex per column [m] (dim 2 x m)

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(vertices, "m", "the corners in order around the polygon, either way round",
                                          catalog::any(), catalog::required));
  }

  /// The rules between the vertices: at least 3, no vertex twice, a positive area, and a strictly convex boundary
  /// that goes round once (every turn the same way, none straight, the turns adding up to one full turn).
  /// \throws ParameterError on "vertices", with the index of the offending vertex where there is one.
  void check(long /*n*/) const {
    const long m = vertices.cols();
    if (m < 3) detail::fail("vertices", "a polygon needs at least 3 vertices, got " + std::to_string(m));
    Eigen::Matrix2Xd V(2, m);
    for (long i = 0; i < m; ++i) V.col(i) = detail::value_of2(vertices.col(i));
    for (long j = 1; j < m; ++j)
      for (long i = 0; i < j; ++i)
        if (detail::same_point(V.col(i), V.col(j)))
          detail::fail("vertices[" + std::to_string(j) + "]",
                       "repeats vertex " + std::to_string(i) + " " + detail::point_text(V(0, j), V(1, j)));
    const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u(0) * v(1) - u(1) * v(0); };
    double area2 = 0, scale = 1;  // twice the signed area (shoelace formula)
    for (long i = 0; i < m; ++i) {
      area2 += cross(V.col(i), V.col((i + 1) % m));
      scale = std::max(scale, V.col(i).cwiseAbs().maxCoeff());
    }
    if (std::abs(area2) <= 1e-12 * scale * scale)
      detail::fail("vertices", "the vertices lie on one line: the polygon has no area");
    const double sign = area2 > 0 ? 1.0 : -1.0, two_pi = 2 * 3.14159265358979323846;
    double turned = 0;  // exterior angles so far: one full turn for a convex boundary, more if it crosses itself
    for (long i = 0; i < m; ++i) {
      const Eigen::Vector2d e1 = V.col(i) - V.col((i + m - 1) % m), e2 = V.col((i + 1) % m) - V.col(i);
      const double turn = sign * cross(e1, e2), tol = 1e-12 * e1.norm() * e2.norm();
      const std::string at = "vertices[" + std::to_string(i) + "]";
      if (turn < -tol) detail::fail(at, "the polygon is not convex at " + detail::point_text(V(0, i), V(1, i)));
      if (turn <= tol)
        detail::fail(at, detail::point_text(V(0, i), V(1, i)) + " lies on the line through its neighbours; leave it out");
      turned += std::atan2(turn, e1.dot(e2));
      if (turned > two_pi + 1e-9)
        detail::fail(at, "the boundary goes round more than once here (it crosses itself)");
    }
  }
};

namespace detail {
/// A circle as the queries use it: centre c [m], radius R [m] and its index in the World.
template <typename Scalar>
struct Disk {
  Eigen::Matrix<Scalar, 2, 1> c;
  Scalar R;
  int id;
};

/// A convex obstacle as the queries use it: a polygon with m >= 3 vertices, or a segment as a 2-gon whose two edges
/// are the wall traversed both ways. Edge i runs from v_i to v_{i+1 mod m}; u_i is its outward unit normal,
/// h_i = u_i . v_i its support value (the polygon is {x : u_i . x <= h_i for all i}), len_i its length.
template <typename Scalar>
struct Convex {
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;  ///< planar points, one per column [m]
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a vector of any length
  Points v, u;             ///< vertices counter-clockwise [m], outward unit normals of the edges (dim 2 x m)
  Vector h, len;           ///< support values u_i . v_i [m] and edge lengths [m] (dim m)
  int edges;               ///< distinct edges: m for a polygon, 1 for a segment
  Eigen::Matrix<Scalar, 2, 1> centre;  ///< centre of a circle around every vertex [m]
  Scalar reach;            ///< its radius [m]: the distance to the obstacle is at least the distance to it minus reach
  int id;                  ///< index in the World

  Convex(const Points& vertices, int edge_count, int index) : v(vertices), edges(edge_count), id(index) {
    using std::sqrt;
    const long m = v.cols();
    u.resize(2, m);
    h.resize(m);
    len.resize(m);
    centre = v.rowwise().mean();
    reach = Scalar(0);
    for (long i = 0; i < m; ++i) {
      const Eigen::Matrix<Scalar, 2, 1> e = v.col((i + 1) % m) - v.col(i);
      len(i) = e.norm();
      u.col(i) << e(1) / len(i), -e(0) / len(i);  // e rotated by -90 degrees: outward for a counter-clockwise boundary
      h(i) = u.col(i).dot(v.col(i));
      const Scalar r = (v.col(i) - centre).norm();
      if (value_of(r) > value_of(reach)) reach = r;
    }
  }
};
}  // namespace detail

/// A world of obstacles of mixed shapes, in one object: each obstacle is checked (catalog::check) and prepared when it
/// is added, so that a query reads precomputed data and allocates nothing. Obstacles are numbered 0, 1, ... in the
/// order they were added; a polygon's vertices are stored counter-clockwise.
template <typename Scalar = double>
class World {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;  ///< planar points, one per column [m]
  static constexpr catalog::Type catalog_type = catalog::Type::obstacles;  ///< a catalog field of its own type

  World() = default;

  /// Adds a disk. \return its index. \throws ParameterError naming the field (center, radius).
  int add(const Circle<Scalar>& c) {
    catalog::check(c);
    disks_.push_back({c.center, c.radius, size()});
    return push(Shape::circle, disks_.size() - 1);
  }
  /// Adds a wall. \return its index. \throws ParameterError naming the field (a, b).
  int add(const Segment<Scalar>& s) {
    catalog::check(s);
    Points v(2, 2);
    v << s.a, s.b;
    convex_.emplace_back(v, 1, size());
    return push(Shape::segment, convex_.size() - 1);
  }
  /// Adds a convex polygon, reversing a clockwise vertex order. \return its index.
  /// \throws ParameterError naming "vertices" and the vertex (see Polygon::check).
  int add(const Polygon<Scalar>& p) {
    catalog::check(p);
    const long m = p.vertices.cols();
    Scalar area2(0);
    for (long i = 0; i < m; ++i) {
      const auto& a = p.vertices.col(i);
      const auto& b = p.vertices.col((i + 1) % m);
      area2 += a(0) * b(1) - a(1) * b(0);
    }
    convex_.emplace_back(value_of(area2) > 0 ? p.vertices : Points(p.vertices.rowwise().reverse()),
                         static_cast<int>(m), size());
    return push(Shape::polygon, convex_.size() - 1);
  }

  /// Number of obstacles.
  int size() const { return static_cast<int>(entries_.size()); }
  /// The shape of obstacle k (0 <= k < size()); ParameterError on "obstacle" for any other k.
  Shape shape(int k) const { return entry(k).first; }
  /// Where obstacle k is prepared: its position in disks() for a circle, in convex() otherwise.
  int slot(int k) const { return entry(k).second; }
  /// Obstacle k as it was added; ParameterError if it is not a circle.
  Circle<Scalar> circle(int k) const {
    const detail::Disk<Scalar>& d = disks_[slot_of(k, Shape::circle)];
    Circle<Scalar> c;
    c.center = d.c;
    c.radius = d.R;
    return c;
  }
  /// Obstacle k as it was added; ParameterError if it is not a segment.
  Segment<Scalar> segment(int k) const {
    const detail::Convex<Scalar>& c = convex_[slot_of(k, Shape::segment)];
    Segment<Scalar> s;
    s.a = c.v.col(0);
    s.b = c.v.col(1);
    return s;
  }
  /// Obstacle k with its vertices counter-clockwise; ParameterError if it is not a polygon.
  Polygon<Scalar> polygon(int k) const {
    Polygon<Scalar> p;
    p.vertices = convex_[slot_of(k, Shape::polygon)].v;
    return p;
  }

  /// The same obstacles on another scalar type (float, AutoDiff), in the same order.
  template <typename NewScalar>
  World<NewScalar> cast() const {
    World<NewScalar> w;
    for (int k = 0; k < size(); ++k) {
      switch (shape(k)) {
        case Shape::circle: {
          Circle<NewScalar> c;
          c.center = circle(k).center.template cast<NewScalar>();
          c.radius = NewScalar(circle(k).radius);
          w.add(c);
          break;
        }
        case Shape::segment: {
          Segment<NewScalar> s;
          s.a = segment(k).a.template cast<NewScalar>();
          s.b = segment(k).b.template cast<NewScalar>();
          w.add(s);
          break;
        }
        case Shape::polygon: {
          Polygon<NewScalar> p;
          p.vertices = polygon(k).vertices.template cast<NewScalar>();
          w.add(p);
          break;
        }
      }
    }
    return w;
  }

  /// The circles, prepared for the queries (clearance.hpp).
  const std::vector<detail::Disk<Scalar>>& disks() const { return disks_; }
  /// The segments and polygons, prepared for the queries (clearance.hpp).
  const std::vector<detail::Convex<Scalar>>& convex() const { return convex_; }

 private:
  int push(Shape s, std::size_t at) {
    entries_.emplace_back(s, static_cast<int>(at));
    return size() - 1;
  }
  const std::pair<Shape, int>& entry(int k) const {
    if (k < 0 || k >= size())
      detail::fail("obstacle", "no obstacle " + std::to_string(k) + " in a world of " + std::to_string(size()));
    return entries_[k];
  }
  int slot_of(int k, Shape s) const {
    static const char* names[] = {"circle", "segment", "polygon"};
    const auto& e = entry(k);
    if (e.first != s)
      detail::fail("obstacle", "obstacle " + std::to_string(k) + " is a " + names[int(e.first)] + ", not a " +
                                   names[int(s)]);
    return e.second;
  }

  std::vector<detail::Disk<Scalar>> disks_;
  std::vector<detail::Convex<Scalar>> convex_;
  std::vector<std::pair<Shape, int>> entries_;  ///< obstacle k: its shape and its slot in disks_ or convex_
};

/// The catalog of obstacle shapes: the Python module and the run files offer exactly these, in this order.
template <typename Scalar = double>
using Obstacles = std::tuple<Circle<Scalar>, Segment<Scalar>, Polygon<Scalar>>;

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
