// Obstacles and the clearance of the arm (issue 12). Until the shapes get their Python classes through the catalog,
// an obstacle is a dict: {"kind": "circle", "center": [x, y], "radius": r}, {"kind": "segment", "a": .., "b": ..},
// {"kind": "polygon", "vertices": [[x, y], ...]}; its keys are the catalog fields of the kind, read from its table.
#include <nrplanar/world/clearance.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.hpp"

namespace nrplanar::python {

namespace {

/// A kind's parameters from a dict, field by field from the kind's catalog table; ValueError/TypeError name the
/// obstacle ("obstacles[2] (circle)") and the key.
template <typename P>
P from_dict(const py::dict& d, const std::string& where) {
  P p;
  std::vector<std::string> keys{"kind"};
  catalog::for_each_row<P>([&](const auto& row, catalog::Type) { keys.emplace_back(row.name); });
  for (const auto& item : d) {
    const std::string key = py::str(item.first);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string allowed;
      for (const std::string& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
      throw py::value_error(where + ": unknown key '" + key + "'; allowed: " + allowed);
    }
  }
  catalog::for_each_field(p, [&](const auto& row, auto& member) {
    using T = std::decay_t<decltype(member)>;
    constexpr catalog::Type type = catalog::type_of<T>();
    const std::string name = row.name;
    if (!d.contains(row.name)) {
      if (row.flags & catalog::required) throw py::value_error(where + ": needs '" + name + "'");
      return;
    }
    const py::handle v = d[row.name];
    if constexpr (type == catalog::Type::number) {
      try {
        member = v.cast<double>();
      } catch (const py::cast_error&) {
        throw py::type_error(where + ": " + name + " must be a number, got " + std::string(py::str(py::type::of(v))));
      }
    } else {
      const Array a = Array::ensure(v);
      if (!a) throw py::type_error(where + ": " + name + " must be an array of numbers");
      if constexpr (type == catalog::Type::point) {
        if (a.ndim() != 1 || a.shape(0) != 2)
          throw py::value_error(where + ": " + name + ": expected a point (2,), got shape " + shape_of(a));
        member = Eigen::Map<const Eigen::Vector2d>(a.data());
      } else {
        static_assert(type == catalog::Type::points, "an obstacle field is a number, a point or points");
        if (a.ndim() != 2 || a.shape(1) != 2)
          throw py::value_error(where + ": " + name + ": expected points (m, 2), got shape " + shape_of(a));
        member = Eigen::Map<const Eigen::Matrix<double, 2, Eigen::Dynamic>>(a.data(), 2, a.shape(0));
      }
    }
  });
  return p;
}

}  // namespace

/// The World of a list of obstacle dicts; every error names the obstacle.
World<double> world_from(const py::sequence& obstacles) {
  World<double> world;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const std::string at = "obstacles[" + std::to_string(k) + "]";
    const py::object o = obstacles[k];
    if (!py::isinstance<py::dict>(o))
      throw py::type_error(at + ": expected a dict such as {'kind': 'circle', 'center': [0, 1], 'radius': 0.2}, got " +
                           std::string(py::str(py::type::of(o))));
    const py::dict d = o.cast<py::dict>();
    if (!d.contains("kind")) throw py::value_error(at + ": needs a 'kind': circle, segment or polygon");
    const std::string kind = py::str(d["kind"]);
    const std::string where = at + " (" + kind + ")";
    try {
      if (kind == Circle<double>::kind.name) world.add(from_dict<Circle<double>>(d, where));
      else if (kind == Segment<double>::kind.name) world.add(from_dict<Segment<double>>(d, where));
      else if (kind == Polygon<double>::kind.name) world.add(from_dict<Polygon<double>>(d, where));
      else throw py::value_error(at + ": unknown kind '" + kind + "'; allowed: circle, segment, polygon");
    } catch (const ParameterError& e) {
      throw py::value_error(where + ": " + e.what());
    }
  }
  return world;
}

void bind_world(py::module_& m) {
  m.def(
      "clearance",
      [](PyModel& p, const Array& q, const py::sequence& obstacles, double link_radius) {
        if (!(link_radius >= 0) || !std::isfinite(link_radius))
          throw py::value_error("link_radius: must be >= 0 and finite, got " + detail::num(link_radius));
        const World<double> world = world_from(obstacles);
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

q (n,) joint angles [rad]; obstacles: a list of dicts {"kind": "circle", "center": [x, y], "radius": r},
{"kind": "segment", "a": [x, y], "b": [x, y]} or {"kind": "polygon", "vertices": [[x, y], ...]} (convex, either way
round) [m]; link_radius: every link is a capsule of this radius [m] >= 0.
Returns (d, grad): d [m] the distance between the nearest link and obstacle, negative when they overlap (minus the
length of the shortest translation that separates them), +inf without obstacles; grad (n,) dd/dq [m/rad].
Batch: q of shape (k, n) gives d (k,) and grad (k, n), computed in C++ without the GIL.)doc",
      py::arg("model"), py::arg("q"), py::arg("obstacles"), py::arg("link_radius") = 0.0);
}

}  // namespace nrplanar::python
