// The clearance of the arm among obstacles (issue 12). The obstacles are nrplanar.Circle, Segment and Polygon (the
// catalog's group "obstacle", bindings/catalog.cpp) or dicts with the same fields: {"kind": "circle", "center":
// [x, y], "radius": r}, {"kind": "segment", "a": .., "b": ..}, {"kind": "polygon", "vertices": [[x, y], ...]}.
#include <nrplanar/world/clearance.hpp>

#include <string>

#include "bindings.hpp"
#include "kinds.hpp"

namespace nrplanar::python {

World<double> world_from(const py::sequence& obstacles) { return world_value(obstacles, "obstacles"); }

void bind_world(py::module_& m) {
  m.def(
      "clearance",
      [](PyModel& p, const Array& q, const py::object& obstacles, double link_radius) {
        if (!(link_radius >= 0) || !std::isfinite(link_radius))
          throw py::value_error("link_radius: must be >= 0 and finite, got " + detail::num(link_radius));
        const World<double> world = world_value(obstacles, "obstacles");
        const long n = p.model.n();
        const States s({{&q, "q"}}, n);
        Output d(s.batch(), {}), grad(s.batch(), {n});
        Clearance<double> c(p.model);
        for_each_state(p, s, [&](Data<double>& data, long i) {
          clearance(p.model, data, s(0, i), world, link_radius, c);
          d.set(i, c.distance);
          grad.set(i, c.gradient);
        });
        const py::object dist = s.batch() < 0 ? py::object(py::float_(*d.array().data())) : py::object(d.array());
        return py::make_tuple(dist, grad.array());
      },
      R"doc(Clearance of the arm: the smallest signed distance between any link and any obstacle, and its gradient.

q (n,) joint angles [rad]; obstacles: a list of nrplanar.Circle(center, radius), Segment(a, b) and
Polygon(vertices) (convex, either way round) [m], or of dicts with their fields and the kind: {"kind": "circle",
"center": [x, y], "radius": r}, ...; link_radius: every link is a capsule of this radius [m] >= 0.
Returns (d, grad): d [m] the distance between the nearest link and obstacle, negative when they overlap (minus the
length of the shortest translation that separates them), +inf without obstacles; grad (n,) dd/dq [m/rad].
Batch: q of shape (k, n) gives d (k,) and grad (k, n), computed in C++ without the GIL.)doc",
      py::arg("model"), py::arg("q"), py::arg("obstacles"), py::arg("link_radius") = 0.0);
}

}  // namespace nrplanar::python
