// The clearance of the arm among obstacles (issue 12). The obstacles are nrplanar.Circle, Segment and Polygon (the
// catalog's group "obstacle", bindings/catalog.cpp) or dicts with the same fields: {"kind": "circle", "center":
// [x, y], "radius": r}, {"kind": "segment", "a": .., "b": ..}, {"kind": "polygon", "vertices": [[x, y], ...]}.
#include <nrplanar/world/clearance.hpp>
#include <nrplanar/world/joint_torques.hpp>

#include <limits>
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
  m.def(
      "joint_torques",
      [](PyModel& p, const py::object& q, const py::object& force, int link, const py::object& along) {
        const long n = p.model.n();
        ArmPoint<double> point;
        point.link = link;
        if (!along.is_none()) point.along = real_number(along, "along");
        Data<double> data(p.model);
        Eigen::VectorXd tau(n);
        try {
          joint_torques(p.model, data, vector_of(q, "q", n), vector_of(force, "force", 2), point, tau);
        } catch (const ParameterError& e) {
          raise_parameter_error("joint_torques", e);
        }
        return tau;
      },
      R"doc(The joint torques tau = J_p(q)^T F [N m] (n,) that the force F [N] (2,) applied at a point of the arm
produces: the point on link `link` (0..n-1; -1 the last) at `along` [m] from its joint (None: the link's end, so
the default is the tip). With F the force the environment applies to the arm, an arm at rest balances
g(q) = tau_motors + joint_torques(model, q, F).)doc",
      py::arg("model"), py::arg("q"), py::arg("force"), py::arg("link") = -1, py::arg("along") = py::none());
}

}  // namespace nrplanar::python
