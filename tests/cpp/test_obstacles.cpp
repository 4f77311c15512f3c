// The obstacle kinds (world/obstacles.hpp): their catalog tables, the checks on bad input (each error names the field
// and the vertex), and the World that holds a mix of them: numbering, read-back, orientation, casts.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <nrplanar/world/obstacles.hpp>

using namespace nrplanar;
using Eigen::Vector2d;

namespace {

/// The ParameterError a call throws: "field index: message", or "no error".
template <typename F>
std::string error_of(F&& call) {
  try {
    call();
  } catch (const ParameterError& e) {
    return e.field() + " " + std::to_string(e.index()) + ": " + e.what();
  }
  return "no error";
}

Polygon<double> polygon(std::initializer_list<Vector2d> points) {
  Polygon<double> p;
  p.vertices.resize(2, static_cast<long>(points.size()));
  long i = 0;
  for (const Vector2d& v : points) p.vertices.col(i++) = v;
  return p;
}

Circle<double> circle(double x, double y, double r) {
  Circle<double> c;
  c.center << x, y;
  c.radius = r;
  return c;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST_CASE("the kinds' catalog entries") {
  CHECK(std::string(Circle<double>::kind.name) == "circle");
  CHECK(std::string(Circle<double>::kind.title) == "Circle");
  CHECK(std::string(Segment<double>::kind.name) == "segment");
  CHECK(std::string(Segment<double>::kind.title) == "Segment");
  CHECK(std::string(Polygon<double>::kind.name) == "polygon");
  CHECK(std::string(Polygon<double>::kind.title) == "Polygon");
  const auto c = catalog::describe<Circle<double>>();
  REQUIRE(c.size() == 2);
  CHECK(c[0].name == "center");
  CHECK(c[0].type == catalog::Type::point);
  CHECK(c[0].unit == "m");
  CHECK(!c[0].has_default);
  CHECK(c[1].name == "radius");
  CHECK(c[1].type == catalog::Type::number);
  CHECK(c[1].range.text() == "> 0");
  const auto s = catalog::describe<Segment<double>>();
  REQUIRE(s.size() == 2);
  CHECK(s[0].name == "a");
  CHECK(s[1].name == "b");
  const auto p = catalog::describe<Polygon<double>>();
  REQUIRE(p.size() == 1);
  CHECK(p[0].name == "vertices");
  CHECK(p[0].type == catalog::Type::points);
}

TEST_CASE("bad circles: the error names the field") {
  World<double> w;
  CHECK(starts_with(error_of([&] { w.add(circle(0, 0, -1)); }), "radius -1: radius: must be > 0, got -1"));
  CHECK(starts_with(error_of([&] { w.add(circle(0, 0, 0)); }), "radius -1: radius: must be > 0, got 0"));
  CHECK(starts_with(error_of([&] { w.add(circle(0, 0, std::nan(""))); }), "radius -1: radius: needed, got nan"));
  CHECK(starts_with(error_of([&] { w.add(circle(std::nan(""), 0, 1)); }), "center 0: center[0]: must be finite"));
  CHECK(starts_with(error_of([&] { w.add(circle(0, INFINITY, 1)); }), "center 1: center[1]: must be finite"));
  Circle<double> not_given;
  not_given.radius = 1;
  CHECK(starts_with(error_of([&] { w.add(not_given); }), "center -1: center: needed, got nan"));
  CHECK(w.size() == 0);  // nothing half-added
}

TEST_CASE("bad segments") {
  World<double> w;
  Segment<double> s;
  s.a << 1, 2;
  s.b << 1, 2;
  CHECK(starts_with(error_of([&] { w.add(s); }), "b -1: b: must differ from a = (1, 2)"));
  s.b << 1 + 1e-14, 2;
  CHECK(starts_with(error_of([&] { w.add(s); }), "b -1: b: must differ"));
  s.b << std::nan(""), 2;
  CHECK(starts_with(error_of([&] { w.add(s); }), "b 0: b[0]: must be finite"));
  s.b << 3, 2;
  CHECK(error_of([&] { w.add(s); }) == "no error");
  CHECK(w.size() == 1);
}

TEST_CASE("bad polygons: the error names the vertex") {
  World<double> w;
  const Vector2d a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b})); }), "vertices -1: vertices: a polygon needs at least 3"));
  CHECK(starts_with(error_of([&] { w.add(Polygon<double>()); }), "vertices -1: vertices: needed"));
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b, c, b})); }), "vertices 3: vertices[3]: repeats vertex 1 (1, 0)"));
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b, b, c})); }), "vertices 2: vertices[2]: repeats vertex 1"));
  // a dent at vertex 2 (either orientation)
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b, Vector2d(0.5, 0.3), c, d})); }),
                    "vertices 2: vertices[2]: the polygon is not convex at (0.5, 0.3)"));
  CHECK(starts_with(error_of([&] { w.add(polygon({d, c, Vector2d(0.5, 0.3), b, a})); }),
                    "vertices 2: vertices[2]: the polygon is not convex"));
  CHECK(starts_with(error_of([&] { w.add(polygon({a, Vector2d(0.5, 0), b, c, d})); }),
                    "vertices 1: vertices[1]: (0.5, 0) lies on the line through its neighbours"));
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b, Vector2d(2, 0)})); }), "vertices -1: vertices: the vertices lie on one line"));
  // a pentagram turns the same way at every corner, but goes round twice
  Polygon<double> star;
  star.vertices.resize(2, 5);
  for (int i = 0; i < 5; ++i)
    star.vertices.col(i) << std::cos(4 * M_PI * i / 5), std::sin(4 * M_PI * i / 5);
  const std::string e = error_of([&] { w.add(star); });
  CHECK(starts_with(e, "vertices "));
  CHECK(e.find("goes round more than once") != std::string::npos);
  CHECK(starts_with(error_of([&] { w.add(polygon({a, b, Vector2d(NAN, 1)})); }), "vertices -1: vertices[2,0]: must be finite"));
  CHECK(w.size() == 0);
  CHECK(error_of([&] { w.add(polygon({a, b, c, d})); }) == "no error");
}

TEST_CASE("World: numbering, read-back, counter-clockwise storage, wrong access") {
  World<double> w;
  Segment<double> s;
  s.a << 2, 0;
  s.b << 2, 1;
  CHECK(w.add(circle(1, 1, 0.5)) == 0);
  CHECK(w.add(polygon({Vector2d(0, 0), Vector2d(0, 1), Vector2d(1, 1), Vector2d(1, 0)})) == 1);  // clockwise
  CHECK(w.add(s) == 2);
  CHECK(w.add(circle(-1, 0, 0.2)) == 3);
  CHECK(w.size() == 4);
  CHECK(w.shape(0) == Shape::circle);
  CHECK(w.shape(1) == Shape::polygon);
  CHECK(w.shape(2) == Shape::segment);
  CHECK(w.circle(3).center == Vector2d(-1, 0));
  CHECK(w.circle(3).radius == 0.2);
  CHECK(w.segment(2).a == s.a);
  CHECK(w.segment(2).b == s.b);
  const Eigen::Matrix2Xd v = w.polygon(1).vertices;
  double area2 = 0;
  for (int i = 0; i < 4; ++i) area2 += v(0, i) * v(1, (i + 1) % 4) - v(1, i) * v(0, (i + 1) % 4);
  CHECK(area2 == Approx(2.0));  // turned round: counter-clockwise
  CHECK(v.col(0) == Vector2d(1, 0));  // the same corners in reverse order
  CHECK(v.col(3) == Vector2d(0, 0));
  CHECK(starts_with(error_of([&] { w.circle(1); }), "obstacle -1: obstacle: obstacle 1 is a polygon, not a circle"));
  CHECK(starts_with(error_of([&] { w.shape(4); }), "obstacle -1: obstacle: no obstacle 4 in a world of 4"));
  CHECK(starts_with(error_of([&] { w.shape(-1); }), "obstacle -1: obstacle: no obstacle -1"));
}

TEST_CASE("World::cast keeps the obstacles and their order") {
  World<double> w;
  w.add(polygon({Vector2d(0, 0), Vector2d(1, 0), Vector2d(0, 1)}));
  w.add(circle(1, 1, 0.5));
  const World<float> f = w.cast<float>();
  REQUIRE(f.size() == 2);
  CHECK(f.shape(0) == Shape::polygon);
  CHECK(f.circle(1).radius == 0.5f);
  CHECK(f.polygon(0).vertices == w.polygon(0).vertices.cast<float>());
}
