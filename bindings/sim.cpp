// nrplanar._nrplanar.simulate / simulate_kinematic, the simulation record and SimulationError.
//
// A built-in controller or task is a factory of C++ closures (bindings/catalog.cpp): every simulation gets a fresh
// copy of the C++ object (its own workspace), so simulations on other threads never share one; with built-ins
// only, the GIL is released for the whole run. A Python callable is called with the GIL held (which then stays
// held). The Python package's nrplanar.simulate() fills in defaults and turns keywords into SolverOptions.
#include "bindings.hpp"
#include "blueprints.hpp"
#include "objects.hpp"

#include <memory>
#include <sstream>

namespace nrplanar::python {

namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

/// A Python callable's output as a vector of n numbers, named by `what`: a non-finite entry is the simulator's to
/// judge (it retries with smaller steps to find where the input stops being finite).
VectorXd returned_vector(const py::object& out, const std::string& what, long n) {
  return vector_of(out, what, n, false);
}

/// True once the interpreter shuts down: a daemon thread still simulating must not take the GIL then (Python ends
/// the thread from inside the acquisition), so its callbacks stop the run instead.
bool finalizing() {
#if PY_VERSION_HEX >= 0x030D0000
  return Py_IsFinalizing();
#else
  return _Py_IsFinalizing();
#endif
}

/// observer(t, q, x, steps, contact) -> False to stop, called after every output sample; contact is None without a
/// contact model, else (points, forces), each (P, 2): the pairs' contact points [m] (NaN while apart) and the
/// environment's forces on the arm there [N]. The simulation may run without the GIL, so the call takes it, and so
/// does the release of the Python object, wherever the last copy dies.
sim::Observer observer_from(const py::object& f) {
  if (!PyCallable_Check(f.ptr()))
    throw py::type_error("observer: expected a callable (t, q, x, steps, contact) -> bool, got " + describe(f));
  const std::shared_ptr<py::object> fn(new py::object(f), [](py::object* p) {
    if (finalizing()) return;  // left to the interpreter's end: taking the GIL now would end this thread
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [fn](const sim::Result& r, long rows) {
    if (finalizing()) return false;  // no GIL to take: the interpreter is going away, and the run with it
    py::gil_scoped_acquire gil;
    const long k = rows - 1;
    py::object contact = py::none();
    if (r.contact_state.cols()) {  // the pairs' columns 2i, 2i+1 as rows of (P, 2)
      const long P = r.contact_state.cols();
      contact = py::make_tuple(Eigen::MatrixXd(r.contact_point.row(k).reshaped<Eigen::RowMajor>(P, 2)),
                               Eigen::MatrixXd(r.contact_pair_force.row(k).reshaped<Eigen::RowMajor>(P, 2)));
    }
    const py::object go = (*fn)(r.t(k), VectorXd(r.q.row(k).transpose()), Vector2d(r.x.row(k).transpose()),
                                r.stats.steps, contact);
    if (go.is_none()) return true;
    if (!PyBool_Check(go.ptr()))
      throw py::type_error("observer: must return True, False or None, got " + describe(go));
    return go.cast<bool>();
  };
}

/// The Python exception that Options::interrupt found pending (KeyboardInterrupt, SystemExit), kept until the run
/// has unwound; the interrupt takes the GIL to look, since a run without Python callbacks runs without it.
struct PendingSignal {
  py::object type, value, trace;
  bool set = false;
};

sim::Interrupt interrupt_into(const std::shared_ptr<PendingSignal>& pending, const py::object& cancel) {
  const std::shared_ptr<py::object> token(new py::object(cancel), [](py::object* p) {
    if (finalizing()) return;
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [pending, token]() {
    if (finalizing()) return true;
    py::gil_scoped_acquire gil;
    if (!token->is_none() && py::cast<bool>(token->attr("is_set")())) return true;  // cancelled by the study
    if (PyErr_CheckSignals() == 0) return false;
    PyObject *type, *value, *trace;
    PyErr_Fetch(&type, &value, &trace);
    PyErr_NormalizeException(&type, &value, &trace);
    pending->type = py::reinterpret_steal<py::object>(type);
    pending->value = py::reinterpret_steal<py::object>(value);
    pending->trace = py::reinterpret_steal<py::object>(trace);
    pending->set = true;
    return true;
  };
}

/// Raises what ended the run, each with .partial_result: the pending signal's exception (KeyboardInterrupt), the
/// controller's own Python exception, nrplanar.CollisionError, or nrplanar.SimulationError.
[[noreturn]] void raise(const sim::SimulationError& e, const PendingSignal& pending) {
  if (e.interrupted() && pending.set) {
    pending.value.attr("partial_result") = py::cast(e.partial_result());
    PyErr_Restore(pending.type.inc_ref().ptr(), pending.value.inc_ref().ptr(),
                  pending.trace ? pending.trace.inc_ref().ptr() : nullptr);
    throw py::error_already_set();
  }
  if (e.cause()) {
    try {
      std::rethrow_exception(e.cause());
    } catch (py::error_already_set& py_error) {
      py_error.value().attr("partial_result") = py::cast(e.partial_result());
      throw;
    } catch (...) {
    }
  }
  const auto* collision = dynamic_cast<const sim::CollisionError*>(&e);
  py::object type = py::module_::import("nrplanar._nrplanar").attr(collision ? "CollisionError" : "SimulationError");
  py::object exc = type(e.what());
  exc.attr("partial_result") = py::cast(e.partial_result());
  exc.attr("time") = e.time();
  exc.attr("flag") = e.flag();
  exc.attr("solver_message") = e.solver_message();
  if (collision) {
    exc.attr("link") = collision->link();
    exc.attr("obstacle") = collision->obstacle();
    exc.attr("point") = Vector2d(collision->point());
  }
  PyErr_SetObject(type.ptr(), exc.ptr());
  throw py::error_already_set();
}

sim::TaskFunction task_from(const py::object& task, const Modeld& model, const VectorXd& q0, bool& python_involved) {
  if (task.is_none()) return {};
  if (py::isinstance<PyTask>(task)) {
    const PyTask& t = task.cast<const PyTask&>();
    double duration = 0;
    return t.bind ? t.bind(model, q0, duration) : t.fn;  // a task that needs the arm: this run's
  }
  if (!PyCallable_Check(task.ptr()))
    throw py::type_error("task: expected None, a built-in task or a callable t -> (x, xd, xdd), got " + describe(task));
  python_involved = true;
  py::function f = py::reinterpret_borrow<py::function>(task);
  return [f](double t, sim::Reference& r) {
    const py::object out = f(t);
    if (!py::isinstance<py::tuple>(out) || py::len(out) != 3)
      throw py::type_error("task: must return a tuple (x, xd, xdd), got " + describe(out));
    const py::tuple parts = py::reinterpret_borrow<py::tuple>(out);
    r.x = returned_vector(parts[0], "task x", 2);
    r.xd = returned_vector(parts[1], "task xd", 2);
    r.xdd = returned_vector(parts[2], "task xdd", 2);
  };
}

sim::Options options_of(const py::object& options, const py::object& observer) {
  if (!py::isinstance<sim::Options>(options))
    throw py::type_error("options: expected an nrplanar.SolverOptions, got " + describe(options));
  sim::Options o = options.cast<sim::Options>();
  if (!observer.is_none()) o.observer = observer_from(observer);
  return o;
}

/// `value` as the settings T into `out` (T, or std::optional<T>); None leaves `out` as it is, anything else but a
/// T is a TypeError naming the argument (T's kind).
template <typename T, typename Out>
void settings_into(const py::object& value, Out& out) {
  if (value.is_none()) return;
  if (!py::isinstance<T>(value))
    throw py::type_error(std::string(T::kind.name) + ": expected None or an nrplanar." + T::kind.title + ", got " +
                         describe(value));
  out = value.cast<T>();
}

/// The plant of a run: its limits (a Limits, or None), obstacles (a list, or None) with the links' capsules (a
/// Collision, or None), the contact with them and the force sensor (a Contact, a ForceSensor, or None).
sim::Plant plant_of(const py::object& limits, const py::object& obstacles, const py::object& collision,
                    const py::object& contact, const py::object& force_sensor) {
  sim::Plant plant;
  settings_into<sim::Limits>(limits, plant.limits);
  if (!obstacles.is_none()) {
    if (!py::isinstance<py::sequence>(obstacles))
      throw py::type_error("obstacles: expected a list of obstacles, got " + describe(obstacles));
    plant.world = world_from(py::reinterpret_borrow<py::sequence>(obstacles));
  }
  settings_into<sim::Collision>(collision, plant.collision);
  settings_into<ContactParams<double>>(contact, plant.contact);
  settings_into<ForceSensorParams<double>>(force_sensor, plant.force_sensor);
  return plant;
}

/// The built-in controller `controller` for an arm of n joints, or TypeError/ValueError saying why not.
const PyController& builtin(const py::object& controller, long n, bool kinematic) {
  const auto& c = controller.cast<const PyController&>();
  if (c.kinematic != kinematic)
    throw py::type_error("controller: " + c.description + (c.kinematic ? " is kinematic; simulate it kinematically"
                                                                       : " is dynamic; simulate it dynamically"));
  if (c.n != n)
    throw py::value_error("controller: built for " + std::to_string(c.n) + " joints, the model has " + std::to_string(n));
  return c;
}

/// Runs `run` without the GIL when no Python callable is involved; a signal (Ctrl-C) reaches it through the
/// interrupt, which looks every few milliseconds of wall time.
template <typename Run>
sim::Result run_released(bool python_involved, sim::Options& o, const py::object& cancel, Run&& run) {
  if (!cancel.is_none() && !py::hasattr(cancel, "is_set"))
    throw py::type_error("cancel: expected None or an object with is_set() (a threading.Event), got " + describe(cancel));
  auto pending = std::make_shared<PendingSignal>();
  o.interrupt = interrupt_into(pending, cancel);
  try {
    if (python_involved) return run();
    py::gil_scoped_release release;
    return run();
  } catch (const sim::SimulationError& e) {
    raise(e, *pending);
  } catch (const ParameterError& e) {
    raise_parameter_error("simulate", e);
  }
}

sim::Result run_dynamic(PyModel& p, const py::object& controller, const py::object& task, const py::object& q0,
                        const py::object& qd0, const py::object& options, const py::object& observer,
                        const py::object& limits, const py::object& obstacles, const py::object& collision,
                        const py::object& cancel, const py::object& contact,
                        const std::vector<std::string>& sensitivities, bool exact_jacobian,
                        const py::object& force_sensor) {
  const long n = p.model.n();
  const VectorXd q = vector_of(q0, "q0", n), qd = vector_of(qd0, "qd0", n);
  sim::Options o = options_of(options, observer);
  const sim::Plant plant = plant_of(limits, obstacles, collision, contact, force_sensor);
  bool python_involved = !observer.is_none();
  if (!sensitivities.empty() || exact_jacobian) {  // the derivatives need the built-ins' C++ code
    if (py::isinstance<PyController>(controller)) builtin(controller, n, false);
    const sim::ControllerBlueprint cb = controller_blueprint_of(controller);
    const sim::TaskBlueprint tb = task_blueprint_of(task);
    const sim::Differentiation d{sensitivities, exact_jacobian};
    return run_released(python_involved, o, cancel,
                        [&] { return run_differentiated(p.model, cb, tb, q, qd, d, o, plant); });
  }
  const sim::TaskFunction task_fn = task_from(task, p.model, q, python_involved);
  sim::ControllerFunction ctrl;
  sim::Signals signals;         // what a built-in controller reports, recorded at the samples
  sim::ControllerStates states;  // and its internal states, integrated with the arm
  if (py::isinstance<PyController>(controller)) {
    ctrl = builtin(controller, n, false).make(&signals, &states);
  } else if (PyCallable_Check(controller.ptr())) {
    python_involved = true;
    py::function f = py::reinterpret_borrow<py::function>(controller);
    ctrl = [f, n](double t, const VectorXd& qq, const VectorXd& qqd, const sim::Reference&, VectorXd& tau) {
      tau = returned_vector(f(t, qq, qqd), "controller output tau", n);
    };
  } else {
    throw py::type_error("controller: expected a built-in controller or a callable (t, q, qd) -> tau, got " +
                         describe(controller));
  }
  return run_released(python_involved, o, cancel,
                      [&] { return sim::simulate(p.model, ctrl, task_fn, q, qd, o, plant, signals, states); });
}

/// A Python integrand point(t, q, qd, tau, e) -> (l, dl/dq, dl/dqd, dl/dtau, dl/de) (arrays (n,), (n,), (n,), (2,))
/// as the cost's sim::Integrand; the run keeps the GIL (python_involved), so the call takes it at no cost.
sim::Integrand integrand_from(const py::object& f, long n) {
  if (!PyCallable_Check(f.ptr()))
    throw py::type_error("integrand: expected a callable (t, q, qd, tau, e) -> (l, dq, dqd, dtau, de), got " +
                         describe(f));
  py::function fn = py::reinterpret_borrow<py::function>(f);
  return [fn, n](double t, const VectorXd& q, const VectorXd& qd, const VectorXd& tau, const Vector2d& e,
                 sim::IntegrandPartials& d) {
    py::gil_scoped_acquire gil;
    const py::object out = fn(t, q, qd, tau, e);
    if (!py::isinstance<py::tuple>(out) || py::len(out) != 5)
      throw py::type_error("integrand: must return (l, dl/dq, dl/dqd, dl/dtau, dl/de), got " + describe(out));
    const py::tuple parts = out.cast<py::tuple>();
    d.q = returned_vector(parts[1], "integrand dl/dq", n);
    d.qd = returned_vector(parts[2], "integrand dl/dqd", n);
    d.tau = returned_vector(parts[3], "integrand dl/dtau", n);
    d.e = returned_vector(parts[4], "integrand dl/de", 2);
    return parts[0].cast<double>();
  };
}

/// The cost of a dynamic run and its gradient by the adjoint method (sim::adjoint_gradient), as a dict.
py::dict run_adjoint_gradient(PyModel& p, const py::object& controller, const py::object& task, const py::object& q0,
                              const py::object& qd0, const py::object& options, const std::vector<std::string>& wrt,
                              const sim::Cost& weights, const py::object& integrand, const py::object& criterion,
                              const py::object& obstacles,
                              const py::object& collision, const py::object& cancel) {
  const long n = p.model.n();
  const VectorXd q = vector_of(q0, "q0", n), qd = vector_of(qd0, "qd0", n);
  sim::Options o = options_of(options, py::none());
  const sim::Plant plant = plant_of(py::none(), obstacles, collision, py::none(), py::none());
  if (py::isinstance<PyController>(controller)) builtin(controller, n, false);
  const sim::ControllerBlueprint cb = controller_blueprint_of(controller);
  const sim::TaskBlueprint tb = task_blueprint_of(task);
  sim::Cost cost = weights;
  if (!integrand.is_none()) cost.integrand = integrand_from(integrand, n);
  cost.w = criterion_blueprint_of(criterion, py::cast(p, py::return_value_policy::reference));
  sim::AdjointGradient g;
  run_released(!integrand.is_none(), o, cancel, [&] {
    g = run_adjoint(p.model, cb, tb, q, qd, wrt, cost, o, plant);
    return sim::Result();
  });
  py::dict out, terms, gradient, backward;
  terms["tracking"] = g.tracking;
  terms["effort"] = g.effort;
  terms["energy"] = g.energy;
  if (!cost.w.empty()) terms["criterion"] = g.criterion;
  terms["terminal"] = g.terminal;
  if (cost.integrand) terms["user"] = g.integral;
  long j = 0;
  for (const auto& [name, size] : g.parameters) {
    gradient[name.c_str()] = VectorXd(g.gradient.segment(j, size));
    j += size;
  }
  backward["steps"] = g.backward.steps;
  backward["rhs_evals"] = g.backward.rhs_evals;
  backward["jacobian_evals"] = g.backward.jacobian_evals;
  backward["error_test_failures"] = g.backward.error_test_failures;
  out["value"] = g.value;
  out["terms"] = terms;
  out["gradient"] = gradient;
  out["backward"] = backward;
  out["result"] = py::cast(std::move(g.run));
  return out;
}

sim::Result run_kinematic(PyModel& p, const py::object& controller, const py::object& task, const py::object& q0,
                          const py::object& options, const py::object& observer, const py::object& limits,
                          const py::object& obstacles, const py::object& collision, const py::object& cancel,
                          const py::object& contact, const py::object& force_sensor) {
  const long n = p.model.n();
  const VectorXd q = vector_of(q0, "q0", n);
  sim::Options o = options_of(options, observer);
  const sim::Plant plant = plant_of(limits, obstacles, collision, contact, force_sensor);
  bool python_involved = !observer.is_none();
  const sim::TaskFunction task_fn = task_from(task, p.model, q, python_involved);
  sim::VelocityFunction ctrl;
  if (py::isinstance<PyController>(controller)) {
    ctrl = builtin(controller, n, true).make_velocity();
  } else if (PyCallable_Check(controller.ptr())) {
    python_involved = true;
    py::function f = py::reinterpret_borrow<py::function>(controller);
    ctrl = [f, n](double t, const VectorXd& qq, const sim::Reference&, VectorXd& qd) {
      qd = returned_vector(f(t, qq), "kinematic controller output qd", n);
    };
  } else {
    throw py::type_error("controller: expected ClikControl or a callable (t, q) -> qd, got " + describe(controller));
  }
  return run_released(python_involved, o, cancel,
                      [&] { return sim::simulate_kinematic(p.model, ctrl, task_fn, q, o, plant); });
}

/// A read-only numpy view of a member of the record, kept alive by the record.
template <typename M>
py::array view(const M& m, py::handle owner) {
  return py::array(py::dtype::of<double>(), {m.rows(), m.cols()},
                   {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * m.rows())},
                   m.data(), owner);
}

/// The blocks of a sensitivity matrix (Result::sensitivity, tau_sensitivity: column d j + i is component i's
/// derivative by the flat parameter j) by parameter name, each (T, d, size) (a copy).
py::dict named_sensitivities(const sim::Result& r, const Eigen::MatrixXd& m, long d) {
  py::dict out;
  const long T = r.size();
  if (m.cols() == 0) return out;
  long j0 = 0;
  for (const auto& [name, size] : r.sensitivity_parameters) {
    py::array_t<double> a({T, d, size});
    auto v = a.mutable_unchecked<3>();
    for (long k = 0; k < T; ++k)
      for (long i = 0; i < d; ++i)
        for (long j = 0; j < size; ++j) v(k, i, j) = m(k, d * (j0 + j) + i);
    out[py::str(name)] = a;
    j0 += size;
  }
  return out;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::object base = py::module_::import("builtins").attr("RuntimeError");
  m.attr("SimulationError") = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "nrplanar._nrplanar.SimulationError",
      "A simulation that could not reach t_end: .time, .flag (CVODE's, 0 if the failure came from outside the "
      "solver), .solver_message and .partial_result (everything recorded up to the failure).",
      base.ptr(), nullptr));
  m.attr("CollisionError") = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "nrplanar._nrplanar.CollisionError",
      "A link touched an obstacle (a SimulationError): .link (0-based), .obstacle (its index), .point (2,) [m] on the "
      "link, .time, and .partial_result up to the contact.",
      m.attr("SimulationError").ptr(), nullptr));

  py::class_<sim::Result>(m, "SimulationResult",
                          "The native record of a simulation; nrplanar.simulate wraps it in an nrplanar.Result.")
      .def_property_readonly("t", [](py::handle self) { const auto& r = self.cast<const sim::Result&>(); return py::array(py::dtype::of<double>(), {r.t.size()}, {static_cast<py::ssize_t>(sizeof(double))}, r.t.data(), self); },
                             "output times [s] (T,)")
      .def_property_readonly("q", [](py::handle self) { return view(self.cast<const sim::Result&>().q, self); }, "joint angles [rad] (T, n)")
      .def_property_readonly("qd", [](py::handle self) { return view(self.cast<const sim::Result&>().qd, self); }, "joint velocities [rad/s] (T, n)")
      .def_property_readonly("qdd", [](py::handle self) { return view(self.cast<const sim::Result&>().qdd, self); },
                             "joint accelerations [rad/s^2] (T, n); (T, 0) in a kinematic run")
      .def_property_readonly("tau", [](py::handle self) { return view(self.cast<const sim::Result&>().tau, self); },
                             "joint torques [N m] (T, n); (T, 0) in a kinematic run")
      .def_property_readonly("tau_applied", [](py::handle self) { return view(self.cast<const sim::Result&>().tau_applied, self); },
                             "torques after saturation [N m] (T, n); (T, 0) without torque limits")
      .def_property_readonly("clearance", [](py::handle self) { const auto& r = self.cast<const sim::Result&>(); return py::array(py::dtype::of<double>(), {r.clearance.size()}, {static_cast<py::ssize_t>(sizeof(double))}, r.clearance.data(), self); },
                             "smallest distance between the arm and the obstacles [m] (T,); (0,) without obstacles")
      .def_property_readonly("contact_force", [](py::handle self) { return view(self.cast<const sim::Result&>().contact_force, self); },
                             "total force the environment applies to the arm [N] (T, 2); (0, 0) without a contact")
      .def_property_readonly("contact_point", [](py::handle self) { return view(self.cast<const sim::Result&>().contact_point, self); },
                             "contact pair i's point in columns 2i, 2i+1 [m] (T, 2P), NaN while apart; P = pairs "
                             "(elements x obstacles)")
      .def_property_readonly("contact_pair_force", [](py::handle self) { return view(self.cast<const sim::Result&>().contact_pair_force, self); },
                             "pair i's force on the arm in columns 2i, 2i+1 [N] (T, 2P)")
      .def_property_readonly("contact_state", [](py::handle self) { return view(self.cast<const sim::Result&>().contact_state, self); },
                             "pair i's state: 0 apart, 1 stick, 2 slip (T, P)")
      .def_property_readonly("contact_energy", [](py::handle self) { return view(self.cast<const sim::Result&>().contact_energy, self); },
                             "from t0 [J] (T, 4): work on the arm of the normal forces, of the friction forces, "
                             "energy dissipated by the contact, and the energy it stores now; the first two sum "
                             "to -(stored - stored at t0) - dissipated")
      .def_property_readonly("measured_force", [](py::handle self) { return view(self.cast<const sim::Result&>().measured_force, self); },
                             "the tip force the controller was given [N] (T, 2): the contact's, or the force "
                             "sensor's reading; (0, 0) without a contact")
      .def_property_readonly(
          "events",
          [](const sim::Result& r) {
            py::list out;
            for (const sim::Event& e : r.events) {
              py::dict d;
              d["time"] = e.time;
              d["kind"] = sim::event_name(e.kind);
              d["index"] = e.index;
              if (e.other >= 0) d["other"] = e.other;
              if (e.value != 0) d["value"] = e.value;
              out.append(d);
            }
            return out;
          },
          "what happened on the way, in time order: dicts with time [s], kind, index (joint or link), other (the "
          "obstacle of a collision or contact), value (the energy an impact lost [J], a contact's d delta/dt at onset "
          "and release [m/s], F_n at stick and slip [N])")
      .def_property_readonly("x", [](py::handle self) { return view(self.cast<const sim::Result&>().x, self); }, "tip position [m] (T, 2)")
      .def_property_readonly("xd", [](py::handle self) { return view(self.cast<const sim::Result&>().xd, self); }, "tip velocity [m/s] (T, 2)")
      .def_property_readonly("x_ref", [](py::handle self) { return view(self.cast<const sim::Result&>().x_ref, self); },
                             "reference position [m] (T, 2), NaN without a task")
      .def_property_readonly("xd_ref", [](py::handle self) { return view(self.cast<const sim::Result&>().xd_ref, self); },
                             "reference velocity [m/s] (T, 2), NaN without a task")
      .def_property_readonly("error", [](py::handle self) { return view(self.cast<const sim::Result&>().error, self); },
                             "task error x_ref - x [m] (T, 2), NaN without a task")
      .def_property_readonly(
          "stats",
          [](const sim::Result& r) {
            const auto& s = r.stats;
            py::dict d;
            d["steps"] = s.steps;
            d["rhs_evals"] = s.rhs_evals;
            d["error_test_failures"] = s.error_test_failures;
            d["nonlinear_iterations"] = s.nonlinear_iterations;
            d["nonlinear_conv_failures"] = s.nonlinear_conv_failures;
            d["sensitivity_rhs_evals"] = s.sensitivity_rhs_evals;
            d["jacobian_evals"] = s.jacobian_evals;
            d["controller_calls"] = s.controller_calls;
            d["reinits"] = s.reinits;
            d["root_evals"] = s.root_evals;
            return d;
          },
          "the solver's counters (dict)")
      .def_property_readonly(
          "sensitivity", [](const sim::Result& r) { return named_sensitivities(r, r.sensitivity, 2 * r.q.cols()); },
          "forward sensitivities d[q, qd](t)/dp by parameter name, each (T, 2n, size) (a copy); empty without")
      .def_property_readonly(
          "signals",
          [](const sim::Result& r) {
            py::dict out;
            for (std::size_t j = 0; j < r.signal_names.size(); ++j)
              out[py::str(r.signal_names[j])] = Eigen::VectorXd(r.signals.col(static_cast<long>(j)));
            return out;
          },
          "what the built-in controller reports after each call (its signals), by name, each (T,) (a copy); empty "
          "for a controller without any, a Python controller, or record_torques=False")
      .def_property_readonly(
          "tau_sensitivity",
          [](const sim::Result& r) { return named_sensitivities(r, r.tau_sensitivity, r.q.cols()); },
          "the commanded torques' sensitivities d tau(t)/dp by parameter name, each (T, n, size) (a copy); empty "
          "without sensitivities or with record_torques=False")
      .def_property_readonly(
          "error_sensitivity", [](const sim::Result& r) { return named_sensitivities(r, r.error_sensitivity, 2); },
          "the task error's sensitivities d(x_ref - x)(t)/dp by parameter name, each (T, 2, size) (a copy); empty "
          "without sensitivities or without a task")
      .def("__len__", [](const sim::Result& r) { return r.size(); })
      .def("__repr__", [](const sim::Result& r) {
        std::ostringstream os;
        os << "nrplanar.SimulationResult(" << r.size() << " samples";
        if (r.size() > 0) os << ", t = " << r.t(0) << " .. " << r.t(r.size() - 1) << " s";
        os << ", n = " << r.q.cols() << ", " << r.stats.steps << " steps, " << r.stats.rhs_evals << " rhs evals)";
        return os.str();
      });

  m.def("simulate", &run_dynamic, R"doc(Dynamic closed-loop simulation with CVODE; returns the native record.

nrplanar.simulate() is the function to call: it fills in defaults, accepts the options as keywords and returns an
nrplanar.Result. Here: model, controller (a built-in controller or a callable (t, q, qd) -> tau), task (None, a
built-in task or a callable t -> (x, xd, xdd)), q0 [rad] (n,), qd0 [rad/s] (n,), options (SolverOptions),
observer (None or a callable (t, q, x, steps, contact) -> bool called after every output sample, contact None or
the pairs' (points, forces), each (P, 2); False stops the run),
limits (None or a Limits), obstacles (None or a list), collision (None or a Collision: the links' capsules), cancel
(None or a threading.Event: set, it stops the run within milliseconds, as Ctrl-C does), contact (None or a
Contact: the obstacles become surfaces the arm presses and slides on), sensitivities (names of parameters: the
record's .sensitivity then holds d[q, qd]/dp for each), exact_jacobian (Newton's Jacobian from AutoDiff); both need
a built-in controller and task; force_sensor (None or a ForceSensor: what the controller measures of the contact
force at the tip).)doc",
        py::arg("model"), py::arg("controller"), py::arg("task"), py::arg("q0"), py::arg("qd0"), py::arg("options"),
        py::arg("observer") = py::none(), py::arg("limits") = py::none(), py::arg("obstacles") = py::none(),
        py::arg("collision") = py::none(), py::arg("cancel") = py::none(), py::arg("contact") = py::none(),
        py::arg("sensitivities") = std::vector<std::string>{}, py::arg("exact_jacobian") = false,
        py::arg("force_sensor") = py::none());
  m.def("adjoint_gradient", &run_adjoint_gradient, R"doc(A dynamic run's cost and its gradient by the adjoint method; returns a dict.

nrplanar.gradient(run, cost, wrt, method="adjoint") is the function to call. Here: model, controller, task (built-in),
q0, qd0, options (SolverOptions), wrt (parameter names, as simulate's sensitivities), weights (Cost), integrand (None
or a callable (t, q, qd, tau, e) -> (l, dl/dq, dl/dqd, dl/dtau, dl/de) at one instant), criterion (None or a built-in
criterion w(q): its name, a table or a Criterion, whose integral the criterion weight weighs), obstacles, collision,
cancel. The dict: value, terms (tracking, effort, energy, terminal, and criterion and user where given), gradient (by
name, each (size,)), backward (the backward integration's counters), result (the forward run's record).)doc",
        py::arg("model"), py::arg("controller"), py::arg("task"), py::arg("q0"), py::arg("qd0"), py::arg("options"),
        py::arg("wrt"), py::arg("weights"), py::arg("integrand") = py::none(), py::arg("criterion") = py::none(),
        py::arg("obstacles") = py::none(),
        py::arg("collision") = py::none(), py::arg("cancel") = py::none());
  m.def("criterion_derivatives", &criterion_derivatives, R"doc(A criterion's w(q) and its exact derivatives at samples.

Returns (w, dw/dq, {name: dw/dtheta}). criterion: a name, a table {kind = ..., ...} or a Criterion; model: the arm
whose parameters theta enter w; q: (T, n) [rad]; wrt: names, of which the arm's (L, Lc, m, I, B, m_load, g0) get
dw/dtheta (T, size) at fixed q. w: (T,), dw/dq: (T, n). The gradient's forward route uses it for the criterion
term.)doc",
        py::arg("criterion"), py::arg("model"), py::arg("q"), py::arg("wrt") = std::vector<std::string>{});
  m.def("simulate_kinematic", &run_kinematic, R"doc(Kinematic closed-loop simulation (state q, input qd); returns the native record.

controller: a kinematic built-in controller (ClikControl) or a callable (t, q) -> qd; the rest as for simulate.)doc",
        py::arg("model"), py::arg("controller"), py::arg("task"), py::arg("q0"), py::arg("options"),
        py::arg("observer") = py::none(), py::arg("limits") = py::none(), py::arg("obstacles") = py::none(),
        py::arg("collision") = py::none(), py::arg("cancel") = py::none(), py::arg("contact") = py::none(),
        py::arg("force_sensor") = py::none());
}

}  // namespace nrplanar::python
