// Obstacles for the world tests: each shape as the reference routes of geometry_reference.hpp see it (RefShape),
// next to the World that holds the same obstacles (Scene), so that a test can query both.
#pragma once

#include <vector>

#include <nrplanar/world/obstacles.hpp>

#include "geometry_reference.hpp"

namespace georef {

/// One obstacle as the reference routes see it.
struct RefShape {
  nrplanar::Shape shape;
  V2 c = V2::Zero();
  double R = 0;
  Pts pts;  // a polygon's vertices (as given) or a wall's two ends
};

/// A World and the same obstacles as RefShapes, in the same order.
struct Scene {
  nrplanar::World<double> world;
  std::vector<RefShape> ref;

  void add(const RefShape& s) {
    using namespace nrplanar;
    if (s.shape == Shape::circle) {
      Circle<double> c;
      c.center = s.c;
      c.radius = s.R;
      world.add(c);
    } else if (s.shape == Shape::segment) {
      Segment<double> w;
      w.a = s.pts[0];
      w.b = s.pts[1];
      world.add(w);
    } else {
      Polygon<double> p;
      p.vertices = columns(s.pts);
      world.add(p);
    }
    ref.push_back(s);
  }
};

/// One obstacle of each kind about the base, within reach of a few 0.4 m links: a disk, a wall and a box.
inline nrplanar::World<double> mixed_world() {
  using namespace nrplanar;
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

}  // namespace georef
