// The catalog's kinds in Python: the native Controller, Task, Criterion and Obstacle objects, SolverOptions, and the
// three functions the Python package builds everything else from: _catalog() (the tables), _build(group, name,
// model, params) and _check(group, name, n, params). The kinds themselves come from the type lists Controllers,
// Tasks, Criteria and Obstacles: a kind added to a list is in Python with no edit here.
#include "bindings.hpp"
#include "kinds.hpp"
#include "objects.hpp"

#include <sstream>

#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/sim/cost.hpp>
#include <nrplanar/task.hpp>
#include <nrplanar/world/contact_law.hpp>
#include <nrplanar/world/force_sensor.hpp>

namespace nrplanar::python {

std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}

const Entry& find_entry(const std::string& group, const std::string& name) {
  std::string allowed;
  for (const Entry& e : registry())
    if (e.group == group) {
      if (e.name == name) return e;
      allowed += (allowed.empty() ? "" : ", ") + e.name;
    }
  throw py::value_error("unknown " + group + " '" + name + "'; allowed values: " + allowed);
}

namespace {

/// "circle, segment, polygon": the names of a group's kinds, for messages.
std::string names_of(const std::string& group) {
  std::string out;
  for (const Entry& e : registry())
    if (e.group == group) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

py::handle parameter_error_type;  // owned by the module (a static py::object would outlive the interpreter)

/// "nrplanar.PseudoinverseControl(Kp=400.0, null_damping=2.0)": the parameters that are required or differ from
/// their defaults.
std::string describe_params(const Entry& e, const py::dict& params) {
  std::ostringstream os;
  os << "nrplanar." << e.title << "(";
  bool first = true;
  for (const py::handle f : e.fields) {
    const py::dict field = py::reinterpret_borrow<py::dict>(f);
    const py::str key = field["name"];
    if (!params.contains(key)) continue;
    const py::object v = params[key];
    if (!field["required"].cast<bool>() && v.equal(field["default"])) continue;
    os << (first ? "" : ", ") << std::string(key) << "=" << std::string(py::repr(v));
    first = false;
  }
  os << ")";
  return os.str();
}

template <typename P>
Built built(const std::string& group, const py::object& model, const P& params, const py::dict& specs) {
  Built b{group, P::kind.name, P::kind.title, "", params_to_python(params, specs), model};
  b.description = describe_params(find_entry(group, P::kind.name), b.params);
  return b;
}

}  // namespace

[[noreturn]] void raise_field_error(PyObject* type, const std::string& title, const std::string& field,
                                    const std::string& message) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(title + ": " + message);
  exc.attr("kind") = title;
  exc.attr("field") = field;
  exc.attr("index") = py::none();
  PyErr_SetObject(type, exc.ptr());
  throw py::error_already_set();
}

[[noreturn]] void raise_parameter_error(const std::string& title, const ParameterError& e) {
  py::object exc = parameter_error_type(title + ": " + e.what());
  exc.attr("kind") = title;
  exc.attr("field") = e.field();
  exc.attr("index") = e.index() >= 0 ? py::object(py::int_(e.index())) : py::object(py::none());
  PyErr_SetObject(parameter_error_type.ptr(), exc.ptr());
  throw py::error_already_set();
}

CriterionValue criterion_value(py::handle v, const Context& ctx, const std::string& name) {
  CriterionValue out;
  if (v.is_none()) return out;
  if (py::isinstance<PyCriterion>(v)) {
    const auto& c = v.cast<const PyCriterion&>();
    if (ctx.n >= 0 && c.n != ctx.n)
      throw py::value_error(name + ": the criterion was built for " + std::to_string(c.n) + " joints, the arm has " +
                            std::to_string(ctx.n));
    out.gradient = c.make_gradient();
    py::dict spec;
    spec["kind"] = c.name;
    for (auto item : c.params) spec[item.first] = item.second;
    out.spec = spec;
    return out;
  }
  py::dict kw;
  std::string kind;
  if (py::isinstance<py::str>(v)) {
    kind = v.cast<std::string>();
  } else if (py::isinstance<py::dict>(v)) {
    for (auto item : py::reinterpret_borrow<py::dict>(v)) {
      if (std::string(py::str(item.first)) == "kind") kind = py::str(item.second);
      else kw[item.first] = item.second;
    }
    if (kind.empty()) throw py::value_error(name + ": a criterion given as a table needs its kind");
  } else {
    throw py::type_error(name + ": expected None, a criterion, its name or a table {kind = ..., ...}, got " +
                         describe(v));
  }
  if (kind == "none") return out;
  const Entry* entry = nullptr;
  try {
    entry = &find_entry("criterion", kind);
  } catch (const py::value_error& e) {
    throw py::value_error(name + ": " + e.what());
  }
  py::dict spec;
  spec["kind"] = kind;
  if (ctx.model.is_none()) {  // checking only: the criterion's parameters, nothing built
    for (auto item : entry->check(ctx.n, kw)) spec[item.first] = item.second;
    out.spec = spec;
    return out;
  }
  const py::object built = entry->build(ctx.model, kw);
  out.gradient = built.cast<const PyCriterion&>().make_gradient();
  for (auto item : built.cast<const PyCriterion&>().params) spec[item.first] = item.second;
  out.spec = spec;
  return out;
}

namespace {

/// The message of the Python exception being handled without its "Title: " prefix, and whether it is a TypeError.
std::pair<std::string, bool> message_of(py::error_already_set& e, const std::string& title) {
  std::string message = py::str(e.value());
  if (message.rfind(title + ": ", 0) == 0) message = message.substr(title.size() + 2);
  return {message, e.matches(PyExc_TypeError)};
}

/// A kind of `group` built from a dict {"kind": name, ...}; a bad kind, key or parameter raises ValueError or
/// TypeError "<where> (<kind>): <message>", `where` naming the field or the list entry.
py::object build_from_dict(const std::string& group, const py::dict& d, const std::string& where) {
  if (!d.contains("kind")) throw py::value_error(where + ": needs a 'kind': " + names_of(group));
  const std::string kind = py::str(d["kind"]);
  const Entry* e = nullptr;
  for (const Entry& candidate : registry())
    if (candidate.group == group && candidate.name == kind) e = &candidate;
  if (!e) throw py::value_error(where + ": unknown kind '" + kind + "'; allowed: " + names_of(group));
  py::dict kw;
  std::vector<std::string> keys{"kind"};
  for (const py::handle f : e->fields) keys.push_back(py::str(f["name"]));
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string allowed;
      for (const std::string& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
      throw py::value_error(where + " (" + kind + "): unknown key '" + key + "'; allowed: " + allowed);
    }
    if (key != "kind") kw[item.first] = item.second;
  }
  try {
    return e->build(py::none(), kw);
  } catch (py::error_already_set& err) {
    const auto [message, type_error] = message_of(err, e->title);
    const std::string text = where + " (" + kind + "): " + message;
    if (type_error) throw py::type_error(text);
    throw py::value_error(text);
  }
}

}  // namespace

TaskValue task_value(py::handle v, const std::string& name) {
  TaskValue out;
  if (v.is_none()) return out;
  py::object built;
  if (py::isinstance<PyTask>(v)) built = py::reinterpret_borrow<py::object>(v);
  else if (py::isinstance<py::dict>(v)) built = build_from_dict("task", py::reinterpret_borrow<py::dict>(v), name);
  else
    throw py::type_error(name + ": expected None, a task (nrplanar.LineTask(...), ...) or a table {kind = ..., ...}, "
                                "got " + describe(v));
  const PyTask& t = built.cast<const PyTask&>();
  out.fn = t.fn;
  py::dict spec;
  spec["kind"] = t.name;
  for (auto item : t.params) spec[item.first] = item.second;
  out.spec = spec;
  return out;
}

World<double> world_value(py::handle v, const std::string& name) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) || py::isinstance<py::dict>(v))
    throw py::type_error(name + ": expected a list of obstacles (nrplanar.Circle, Segment, Polygon or dicts), got " +
                         describe(v));
  const py::sequence items = py::reinterpret_borrow<py::sequence>(v);
  World<double> world;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string at = name + "[" + std::to_string(k) + "]";
    py::object o = items[k];
    if (py::isinstance<py::dict>(o)) o = build_from_dict("obstacle", o.cast<py::dict>(), at);
    else if (!py::isinstance<PyObstacle>(o))
      throw py::type_error(at + ": expected a dict such as {'kind': 'circle', 'center': [0, 1], 'radius': 0.2} or an "
                                "nrplanar.Circle, Segment or Polygon, got " + describe(o));
    o.cast<const PyObstacle&>().add(world);
  }
  return world;
}

py::list world_to_python(const World<double>& world) {
  py::list out;
  for (int k = 0; k < world.size(); ++k) {
    py::dict d;
    const auto put = [&](const auto& shape) {
      d["kind"] = shape.kind.name;
      for (auto item : params_to_python(shape, py::dict())) d[item.first] = item.second;
    };
    switch (world.shape(k)) {
      case Shape::circle: put(world.circle(k)); break;
      case Shape::segment: put(world.segment(k)); break;
      case Shape::polygon: put(world.polygon(k)); break;
    }
    out.append(d);
  }
  return out;
}

namespace {

Context context_of(const py::object& model) {
  Context ctx;
  ctx.model = model;
  ctx.n = model.cast<const PyModel&>().model.n();
  return ctx;
}

template <typename T, typename = void>
struct is_kinematic : std::false_type {};
template <typename T>
struct is_kinematic<T, std::void_t<decltype(T::kinematic)>> : std::bool_constant<T::kinematic> {};
template <typename T, typename = void>
struct has_duration : std::false_type {};
template <typename T>
struct has_duration<T, std::void_t<decltype(std::declval<const T&>().duration())>> : std::true_type {};

template <typename C>
void add_controller() {
  using P = typename C::Params;
  Entry e = entry<P>("controller");
  e.build = [](const py::object& model, const py::dict& kw) -> py::object {
    const Context ctx = context_of(model);
    py::dict specs;
    const P params = params_from<P>(kw, ctx, specs);
    const Modeld& arm = model.cast<const PyModel&>().model;
    PyController c;
    static_cast<Built&>(c) = built("controller", model, params, specs);
    c.n = arm.n();
    try {
      if constexpr (is_kinematic<C>::value) {
        c.kinematic = true;
        c.make_velocity = [prototype = C(arm, params)]() -> sim::VelocityFunction {
          auto k = std::make_shared<C>(prototype);
          return [k](double t, const Eigen::VectorXd& q, const sim::Reference& r, Eigen::VectorXd& qd) {
            k->compute(t, q, r, qd);
          };
        };
      } else {
        c.make = [prototype = C(arm, params)](sim::Signals* signals,
                                              sim::ControllerStates* states) -> sim::ControllerFunction {
          auto k = std::make_shared<C>(prototype);
          if (signals) *signals = sim::signals_of(std::shared_ptr<const C>(k));
          if (states) *states = sim::states_of(k);
          return [k](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const sim::Reference& r,
                     Eigen::VectorXd& tau) { k->compute(t, q, qd, r, tau); };
        };
      }
    } catch (const ParameterError& err) {
      raise_parameter_error(P::kind.title, err);
    }
    return py::cast(std::move(c));
  };
  if constexpr (catalog::has_signals<C>::value) {
    const auto add = [&](const auto& g) {
      py::dict d;
      d["name"] = g.name;
      d["unit"] = g.unit;
      d["doc"] = g.doc;
      e.signals.append(d);
    };
    std::apply([&](const auto&... g) { (add(g), ...); }, C::signals());
  }
  registry().push_back(std::move(e));
}

/// A task of a kind that needs the arm: built at once when the arm and the start q0 are known, else when a run
/// supplies them (PyTask::bind); until then calling it says so.
template <typename T>
py::object needing_model(const py::object& model, const py::dict& kw) {
  using P = typename T::Params;
  py::dict specs;
  const P params = params_from<P>(kw, model.is_none() ? Context{} : context_of(model), specs);
  PyTask t;
  static_cast<Built&>(t) = built("task", model, params, specs);
  t.bind = [params](const Model<double>& arm, const Eigen::VectorXd& q0, double& duration) -> sim::TaskFunction {
    try {
      auto shared = std::make_shared<const T>(arm, params, q0);
      duration = value_of(shared->duration());
      return [shared](double time, sim::Reference& r) { (*shared)(time, r); };
    } catch (const InfeasiblePathError& err) {  // keeps .s and .grid_index (bindings/timing.cpp)
      throw InfeasiblePathError(err.field(), std::string(P::kind.title) + ": " + err.what(), err.index(), err.s(),
                                err.grid_index());
    } catch (const ParameterError& err) {
      raise_parameter_error(P::kind.title, err);
    }
  };
  if (!model.is_none() && params.q0.size()) {
    t.fn = t.bind(model.cast<const PyModel&>().model, params.q0, t.duration);
    t.bind = nullptr;
  } else {
    t.fn = [](double, sim::Reference&) {
      throw py::value_error(std::string(P::kind.title) + ": its reference needs the arm: simulate() builds it for the "
                            "run's model and initial configuration (or build it with a model and q0)");
    };
  }
  return py::cast(std::move(t));
}

template <typename T>
py::object independent_of_model(const py::object&, const py::dict& kw) {
  using P = typename T::Params;
  py::dict specs;
  const P params = params_from<P>(kw, Context{}, specs);
  PyTask t;
  static_cast<Built&>(t) = built("task", py::none(), params, specs);
  try {
    auto shared = std::make_shared<const T>(params);
    if constexpr (has_duration<T>::value) t.duration = value_of(shared->duration());
    t.fn = [shared](double time, sim::Reference& r) { (*shared)(time, r); };
  } catch (const ParameterError& err) {
    raise_parameter_error(P::kind.title, err);
  }
  return py::cast(std::move(t));
}

template <typename T>
void add_task() {
  Entry e = entry<typename T::Params>("task");
  if constexpr (needs_model<T>::value) e.build = &needing_model<T>;
  else e.build = &independent_of_model<T>;
  registry().push_back(std::move(e));
}

template <typename C>
void add_criterion() {
  using P = typename C::Params;
  Entry e = entry<P>("criterion");
  e.build = [](const py::object& model, const py::dict& kw) -> py::object {
    const Context ctx = context_of(model);
    py::dict specs;
    const P params = params_from<P>(kw, ctx, specs);
    const Modeld& arm = model.cast<const PyModel&>().model;
    PyCriterion c;
    static_cast<Built&>(c) = built("criterion", model, params, specs);
    c.n = arm.n();
    try {
      const C prototype(arm, params);
      auto shared = std::make_shared<C>(prototype);
      c.make_gradient = [prototype]() -> std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)> {
        return gradient_of(prototype);
      };
      c.evaluate = [shared](const Eigen::VectorXd& q, Eigen::VectorXd* grad) {
        return grad ? shared->gradient(q, *grad) : shared->value(q);
      };
    } catch (const ParameterError& err) {
      raise_parameter_error(P::kind.title, err);
    }
    return py::cast(std::move(c));
  };
  registry().push_back(std::move(e));
}

template <typename P>
void add_obstacle() {
  Entry e = entry<P>("obstacle");
  e.build = [](const py::object&, const py::dict& kw) -> py::object {
    py::dict specs;
    const P params = params_from<P>(kw, Context{}, specs);
    PyObstacle o;
    static_cast<Built&>(o) = built("obstacle", py::none(), params, specs);
    o.add = [params](World<double>& world) { world.add(params); };
    return py::cast(std::move(o));
  };
  registry().push_back(std::move(e));
}

template <typename... C>
void add_controllers(std::tuple<C...>*) { (add_controller<C>(), ...); }
template <typename... T>
void add_tasks(std::tuple<T...>*) { (add_task<T>(), ...); }
template <typename... C>
void add_criteria(std::tuple<C...>*) { (add_criterion<C>(), ...); }
template <typename... O>
void add_obstacles(std::tuple<O...>*) { (add_obstacle<O>(), ...); }

/// Python's view of a native object's kind and parameters, shared by the three classes.
template <typename Class>
void bind_built(Class& cls) {
  using T = typename Class::type;
  cls.def_property_readonly("kind", [](const T& b) { return b.name; }, "the kind's run-file name")
      .def_property_readonly("params", [](const T& b) { return py::dict(b.params); },
                             "the parameters, defaults filled in (a copy)")
      .def("__repr__", [](const T& b) { return b.description; })
      .def("__reduce__", [](const T& b) { return b.reduce(); });
}

/// A plain settings kind (SolverOptions, Limits, Contact) as a Python class: keyword construction checked by its
/// table (with `positional`, the fields may also come as arguments, in the table's order), a property per field
/// (each assignment checked too), to_dict, equality, repr and pickling.
template <typename T>
void bind_settings(py::module_& m, const std::string& group, const std::string& extra_doc, bool positional = false) {
  Entry e = entry<T>(group);
  e.build = [](const py::object&, const py::dict& kw) -> py::object {
    py::dict specs;
    return py::cast(params_from<T>(kw, Context{}, specs));
  };
  registry().push_back(e);
  static const std::string doc = std::string(T::kind.summary) + extra_doc;
  py::class_<T> cls(m, T::kind.title, doc.c_str());
  T prototype;
  if (positional) {
    std::vector<std::string> names;
    catalog::for_each_field(prototype, [&](const auto& row, auto&) { names.emplace_back(row.name); });
    cls.def(py::init([names](const py::args& args, const py::kwargs& kw) {
      if (args.size() > names.size())
        throw py::type_error(std::string(T::kind.title) + ": takes at most " + std::to_string(names.size()) +
                             " positional arguments, got " + std::to_string(args.size()));
      py::dict all(kw);
      for (std::size_t i = 0; i < args.size(); ++i) {
        if (all.contains(names[i].c_str()))
          throw py::type_error(std::string(T::kind.title) + ": got " + names[i] + " twice, as argument " +
                               std::to_string(i + 1) + " and as a keyword");
        all[names[i].c_str()] = args[i];
      }
      py::dict specs;
      return params_from<T>(all, Context{}, specs);
    }));
  } else {
    cls.def(py::init([](const py::kwargs& kw) {
      py::dict specs;
      return params_from<T>(kw, Context{}, specs);
    }));
  }
  catalog::for_each_field(prototype, [&](const auto& row, auto& member) {
    using M = std::decay_t<decltype(member)>;
    cls.def_property(
        row.name, [row](const T& o) { return convert::to_python(row, static_cast<const M&>(row.get(o))); },
        [row](T& o, const py::object& v) {
          T next = o;
          py::dict specs;
          try {
            const T defaults{};
            if (v.is_none()) row.get(next) = row.get(defaults);
            else convert::from_python(row, row.get(next), v, Context{}, specs);
            catalog::check(next);
          } catch (const ParameterError& err) {
            raise_parameter_error(T::kind.title, err);
          }
          o = next;
        },
        row.doc);
  });
  const std::string name = T::kind.name;
  cls.def("to_dict", [](const T& o) { return params_to_python(o, py::dict()); },
          "the settings as a dict of plain values (the keywords that rebuild them)")
      .def("__repr__", [group, name](const T& o) {
        return describe_params(find_entry(group, name), params_to_python(o, py::dict()));
      })
      .def("__eq__", [](const T& a, const T& b) {
        return params_to_python(a, py::dict()).equal(params_to_python(b, py::dict()));
      })
      .def("__reduce__", [group, name](const T& o) {
        return py::make_tuple(py::object(py::module_::import("nrplanar._nrplanar").attr("_build")),
                              py::make_tuple(group, name, py::none(), params_to_python(o, py::dict())));
      });
}

}  // namespace

void bind_catalog(py::module_& m) {
  parameter_error_type = py::handle(
      PyErr_NewExceptionWithDoc("nrplanar._nrplanar.ParameterError",
                                "A parameter that fails its check: .kind names the kind (the class), .field the "
                                "parameter, .index the entry (None for the whole parameter).",
                                PyExc_ValueError, nullptr));
  m.attr("ParameterError") = py::reinterpret_steal<py::object>(parameter_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      py::object exc = parameter_error_type(e.what());
      exc.attr("kind") = py::none();
      exc.attr("field") = e.field();
      exc.attr("index") = e.index() >= 0 ? py::object(py::int_(e.index())) : py::object(py::none());
      PyErr_SetObject(parameter_error_type.ptr(), exc.ptr());
    }
  });

  py::class_<PyCriterion> criterion(m, "Criterion", "A performance criterion w(q) with its analytic gradient.");
  bind_built(criterion);
  criterion
      .def("value", [](PyCriterion& c, const py::object& q) { return c.evaluate(vector_of(q, "q", c.n), nullptr); },
           "w(q)", py::arg("q"))
      .def(
          "gradient",
          [](PyCriterion& c, const py::object& q) {
            Eigen::VectorXd g(c.n);
            const double w = c.evaluate(vector_of(q, "q", c.n), &g);
            return py::make_tuple(w, g);
          },
          "returns (w, dw/dq)", py::arg("q"));

  py::class_<PyObstacle> obstacle(m, "Obstacle",
                                  "An obstacle in the task plane (a circle, a wall segment or a convex polygon), "
                                  "checked when it was made; give a list of them to clearance() or to a "
                                  "controller's obstacles.");
  bind_built(obstacle);

  py::class_<PyTask> task(m, "Task", "A built-in task: call it with t [s] for (x_r, xd_r, xdd_r).");
  bind_built(task);
  task.def(
          "__call__",
          [](const PyTask& t, const py::handle& time) {
            sim::Reference r;
            t.fn(real_number(time, "t"), r);
            return py::make_tuple(Eigen::Vector2d(r.x), Eigen::Vector2d(r.xd), Eigen::Vector2d(r.xdd));
          },
          py::arg("t"))
      .def_property_readonly("duration", [](const PyTask& t) { return t.duration; },
                             "end time of the motion [s] (0 for a task that never ends: a point, a circle, or that "
                             "needs the arm and was built without it)")
      .def(
          "bound",
          [](const PyTask& t, const py::object& model, const py::object& q0) {
            if (!t.bind) return t;
            if (!py::isinstance<PyModel>(model))
              throw py::type_error("model: expected an nrplanar.Model, got " + describe(model));
            const Modeld& arm = model.cast<const PyModel&>().model;
            PyTask out = t;
            out.fn = t.bind(arm, vector_of(q0, "q0", arm.n()), out.duration);
            out.bind = nullptr;
            return out;
          },
          "This task for the arm `model` starting at q0 [rad] (n,): what simulate() does with a task that needs the "
          "arm (TimeOptimalPathTask); any other task is returned as it is. Its kind and parameters stay the same.",
          py::arg("model"), py::arg("q0"));

  py::class_<PyController> controller(m, "Controller", "A built-in controller; it runs in C++, without Python in the loop.");
  bind_built(controller);
  controller
      .def_property_readonly("kinematic", [](const PyController& c) { return c.kinematic; },
                             "True for a velocity-level controller (its output is qd, for kinematic simulation)")
      .def(
          "__call__",
          [](const PyController& c, const py::handle& t, const py::object& q, const py::object& qd,
             const py::object& task) {
            sim::Reference ref;
            if (!task.is_none()) {
              if (!py::isinstance<PyTask>(task)) throw py::type_error("task: expected None or a built-in task");
              task.cast<const PyTask&>().fn(real_number(t, "t"), ref);
            }
            const Eigen::VectorXd qv = vector_of(q, "q", c.n);
            Eigen::VectorXd out = Eigen::VectorXd::Zero(c.n);
            if (c.kinematic) {
              c.make_velocity()(real_number(t, "t"), qv, ref, out);
            } else {
              if (qd.is_none()) throw py::value_error("qd: a dynamic controller needs the joint velocities");
              c.make(nullptr, nullptr)(real_number(t, "t"), qv, vector_of(qd, "qd", c.n), ref, out);
            }
            return out;
          },
          R"doc(The controller's output for one state: tau [N m] (dynamic) or qd [rad/s] (kinematic; qd unused),
with the reference of `task` at t (None: zero reference). A fresh copy of the controller is used (its internal
states, if it has any, at their initial values).)doc",
          py::arg("t"), py::arg("q"), py::arg("qd") = py::none(), py::arg("task") = py::none());

  // The registry holds Python objects (the tables): empty it while the interpreter still runs.
  py::module_::import("atexit").attr("register")(py::cpp_function([] { registry().clear(); }));
  add_controllers(static_cast<Controllers<double>*>(nullptr));
  add_tasks(static_cast<Tasks<double>*>(nullptr));
  add_criteria(static_cast<Criteria<double>*>(nullptr));
  add_obstacles(static_cast<Obstacles<double>*>(nullptr));
  bind_settings<sim::Options>(m, "solver", "\n\nKeywords: the fields of nrplanar.catalog.entry('solver', 'solver'); every "
                                           "one but t_end has a default.");
  bind_settings<sim::Limits>(m, "limits", "\n\nKeywords: the fields of nrplanar.catalog.entry('limits', 'limits'); a "
                                          "vector left out (None) is no limit.");
  bind_settings<ContactParams<double>>(m, "contact",
                                       "\n\nArguments: the fields of nrplanar.catalog.entry('contact', 'contact'), in "
                                       "order (Contact(stiffness, damping, friction)) or as keywords; "
                                       "simulate(..., obstacles=[...], contact=Contact(...)).",
                                       true);
  bind_settings<sim::Collision>(m, "collision", "\n\nKeywords: the fields of nrplanar.catalog.entry('collision', "
                                                "'collision'); simulate(..., obstacles=[...], link_radius=...) "
                                                "makes one.");
  bind_settings<sim::Cost>(m, "cost", "\n\nKeywords: the fields of nrplanar.catalog.entry('cost', 'cost'), each 0 by "
                                      "default; nrplanar.gradient(run, {'tracking': 1e6}, ...) makes one.");
  bind_settings<ForceSensorParams<double>>(m, "force_sensor",
                                           "\n\nKeywords: the fields of nrplanar.catalog.entry('force_sensor', "
                                           "'force_sensor'); simulate(..., contact=Contact(...), "
                                           "force_sensor=ForceSensor(...)).");

  m.def(
      "_catalog",
      [] {
        py::list out;
        for (const Entry& e : registry()) {
          py::dict d;
          d["group"] = e.group;
          d["name"] = e.name;
          d["title"] = e.title;
          d["summary"] = e.summary;
          d["follows_task"] = e.follows_task;
          d["kinematic"] = e.kinematic;
          d["fields"] = e.fields;
          d["signals"] = e.signals;
          out.append(d);
        }
        return out;
      },
      "Every kind's table: a list of dicts (group, name, title, summary, fields, signals).");
  m.def(
      "_build",
      [](const std::string& group, const std::string& name, const py::object& model, const py::dict& params) {
        const Entry& e = find_entry(group, name);
        if (!model.is_none() && !py::isinstance<PyModel>(model))
          throw py::type_error("model: expected an nrplanar.Model, got " + describe(model));
        if (model.is_none() && (group == "controller" || group == "criterion"))
          throw py::type_error(e.title + ": needs the arm (an nrplanar.Model) as its first argument");
        return e.build(model, params);
      },
      "Build a kind's native object from its parameters (a dict of keywords).", py::arg("group"), py::arg("name"),
      py::arg("model"), py::arg("params"));
  m.def(
      "_check",
      [](const std::string& group, const std::string& name, long n, const py::dict& params) {
        return find_entry(group, name).check(n, params);
      },
      "Check a kind's parameters for an arm of n joints (-1: unknown) without building anything; returns them "
      "with the defaults filled in.",
      py::arg("group"), py::arg("name"), py::arg("n"), py::arg("params"));
}

}  // namespace nrplanar::python
