// nrplanar.simulate / simulate_kinematic, the built-in controllers, tasks and criteria, Result and SimulationError.
//
// A built-in controller or task is a factory of C++ closures: every simulation gets a fresh copy of the C++
// object (its own workspace), so simulations on other threads never share one; with built-ins only, the GIL is
// released for the whole run. A Python callable is called with the GIL held (the GIL then stays held).
#include "bindings.hpp"

#include <memory>
#include <sstream>

#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

namespace nrplanar::python {

namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using Gradient = std::function<void(const VectorXd&, VectorXd&)>;

/// A criterion: value and gradient from Python, and fresh gradient closures for the null-space terms.
struct PyCriterion {
  std::string name;
  long n;
  std::function<Gradient()> make_gradient;
  std::function<double(const VectorXd&, VectorXd*)> evaluate;  // value, and the gradient when asked
};

template <typename C>
PyCriterion make_criterion(std::string name, long n, C prototype) {
  auto shared = std::make_shared<C>(prototype);
  PyCriterion c;
  c.name = std::move(name);
  c.n = n;
  c.make_gradient = [prototype]() -> Gradient { return gradient_of(prototype); };
  c.evaluate = [shared](const VectorXd& q, VectorXd* grad) { return grad ? shared->gradient(q, *grad) : shared->value(q); };
  return c;
}

struct PyController {
  std::string description;
  long n;
  bool kinematic = false;
  std::function<sim::ControllerFunction()> make;      // dynamic controllers
  std::function<sim::VelocityFunction()> make_velocity;  // kinematic (ClikControl)
};

template <typename C>
PyController dynamic_controller(std::string description, long n, C prototype) {
  PyController p;
  p.description = std::move(description);
  p.n = n;
  p.make = [prototype]() -> sim::ControllerFunction {
    auto c = std::make_shared<C>(prototype);
    return [c](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& r, VectorXd& tau) {
      c->compute(t, q, qd, r, tau);
    };
  };
  return p;
}

struct PyTask {
  std::string description;
  sim::TaskFunction fn;
  double duration = 0;
};

template <typename T>
PyTask make_task(std::string description, T task, double duration) {
  auto shared = std::make_shared<const T>(std::move(task));  // const operator(): safe to share between runs
  return PyTask{std::move(description), [shared](double t, sim::Reference& r) { (*shared)(t, r); }, duration};
}

Vector2d point_arg(const Array& a, const char* name) {
  return Vector2d(vector_arg(a, name, 2));
}

NullSpaceTerm<double> null_term(double damping, const py::object& criterion, double gain, long n) {
  NullSpaceTerm<double> ns;
  ns.damping = damping;
  ns.gain = gain;
  if (!criterion.is_none()) {
    const auto& c = criterion.cast<const PyCriterion&>();
    if (c.n != n)
      throw py::value_error("criterion: built for " + std::to_string(c.n) + " joints, the controller has " +
                            std::to_string(n));
    ns.gradient = c.make_gradient();
  }
  return ns;
}

void check_gain(double v, const char* name) {
  if (!std::isfinite(v)) throw py::value_error(std::string(name) + " must be finite, got " + std::to_string(v));
}

TaskGains<double> gains(double kp, double kv) {
  check_gain(kp, "Kp");
  check_gain(kv, "Kv");
  return TaskGains<double>(kp, kv);
}

/// A Python callable controller(t, q, qd) -> tau (or qd for a kinematic run), checked for shape.
VectorXd call_python(const py::function& f, long n, double t, const VectorXd& q, const VectorXd* qd) {
  py::object out = qd ? f(t, q, *qd) : f(t, q);
  const Array a = py::cast<Array>(out);
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(qd ? "controller" : "kinematic controller") + " returned shape " + shape_of(a) +
                          ", expected (" + std::to_string(n) + ",)");
  return Eigen::Map<const VectorXd>(a.data(), n);
}

/// observer(t, q, x, steps) -> False to stop, called after every output sample. The simulation may run without
/// the GIL, so the call takes it, and so does the release of the Python object, wherever the last copy dies.
sim::Observer observer_from(const py::object& f) {
  if (!PyCallable_Check(f.ptr())) throw py::type_error("observer: expected a callable (t, q, x, steps) -> bool");
  const std::shared_ptr<py::object> fn(new py::object(f), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [fn](const sim::Result& r, long rows) {
    py::gil_scoped_acquire gil;
    const long k = rows - 1;
    const py::object go = (*fn)(r.t(k), VectorXd(r.q.row(k).transpose()), Vector2d(r.x.row(k).transpose()),
                                r.stats.steps);
    return go.is_none() || py::cast<bool>(go);
  };
}

sim::Options options_from(double t_end, const py::kwargs& kw) {
  sim::Options o;
  o.t_end = t_end;
  for (auto item : kw) {
    const std::string key = py::cast<std::string>(item.first);
    const py::handle v = item.second;
    if (key == "method") {
      const std::string m = py::cast<std::string>(v);
      if (m == "adams") o.method = sim::Method::adams;
      else if (m == "bdf") o.method = sim::Method::bdf;
      else throw py::value_error("method: expected 'adams' or 'bdf', got '" + m + "'");
    } else if (key == "t0") o.t0 = py::cast<double>(v);
    else if (key == "rtol") o.rtol = py::cast<double>(v);
    else if (key == "atol") o.atol = py::cast<double>(v);
    else if (key == "max_step") o.max_step = py::cast<double>(v);
    else if (key == "dt") o.dt = py::cast<double>(v);
    else if (key == "output_times") {
      if (!v.is_none()) o.output_times = py::cast<std::vector<double>>(v);
    } else if (key == "observer") {
      if (!v.is_none()) o.observer = observer_from(py::reinterpret_borrow<py::object>(v));
    } else if (key == "max_steps") o.max_steps = py::cast<long>(v);
    else if (key == "control_period") o.control_period = py::cast<double>(v);
    else
      throw py::type_error("simulate() got an unexpected option '" + key +
                           "'; options: method, t0, rtol, atol, max_step, dt, output_times, max_steps, control_period, "
                           "observer");
  }
  return o;
}

/// Raises the controller's own Python exception, or nrplanar.SimulationError, each with .partial_result.
[[noreturn]] void raise(const sim::SimulationError& e) {
  if (e.cause()) {
    try {
      std::rethrow_exception(e.cause());
    } catch (py::error_already_set& py_error) {
      py_error.value().attr("partial_result") = py::cast(e.partial_result());
      throw;
    } catch (...) {
    }
  }
  py::object type = py::module_::import("nrplanar._nrplanar").attr("SimulationError");
  py::object exc = type(e.what());
  exc.attr("partial_result") = py::cast(e.partial_result());
  exc.attr("time") = e.time();
  exc.attr("flag") = e.flag();
  exc.attr("solver_message") = e.solver_message();
  PyErr_SetObject(type.ptr(), exc.ptr());
  throw py::error_already_set();
}

sim::TaskFunction task_from(const py::object& task, bool& python_involved) {
  if (task.is_none()) return {};
  if (py::isinstance<PyTask>(task)) return task.cast<const PyTask&>().fn;
  if (!PyCallable_Check(task.ptr())) throw py::type_error("task: expected None, a built-in task or a callable t -> (x, xd, xdd)");
  python_involved = true;
  py::function f = py::reinterpret_borrow<py::function>(task);
  return [f](double t, sim::Reference& r) {
    const py::tuple out = py::cast<py::tuple>(f(t));
    if (out.size() != 3) throw py::value_error("task: must return (x, xd, xdd)");
    r.x = point_arg(py::cast<Array>(out[0]), "task x");
    r.xd = point_arg(py::cast<Array>(out[1]), "task xd");
    r.xdd = point_arg(py::cast<Array>(out[2]), "task xdd");
  };
}

sim::Result run_dynamic(PyModel& p, const py::object& controller, const py::object& task, double t_end,
                        const Array& q0, const Array& qd0, const py::kwargs& kw) {
  const long n = p.model.n();
  const VectorXd q = vector_arg(q0, "q0", n), qd = vector_arg(qd0, "qd0", n);
  const sim::Options o = options_from(t_end, kw);
  bool python_involved = false;
  const sim::TaskFunction task_fn = task_from(task, python_involved);
  sim::ControllerFunction ctrl;
  if (py::isinstance<PyController>(controller)) {
    const auto& c = controller.cast<const PyController&>();
    if (c.kinematic) throw py::type_error("controller: " + c.description + " is kinematic; use simulate_kinematic");
    if (c.n != n)
      throw py::value_error("controller: built for " + std::to_string(c.n) + " joints, the model has " + std::to_string(n));
    ctrl = c.make();
  } else if (PyCallable_Check(controller.ptr())) {
    python_involved = true;
    py::function f = py::reinterpret_borrow<py::function>(controller);
    ctrl = [f, n](double t, const VectorXd& qq, const VectorXd& qqd, const sim::Reference&, VectorXd& tau) {
      tau = call_python(f, n, t, qq, &qqd);
    };
  } else {
    throw py::type_error("controller: expected a built-in controller or a callable (t, q, qd) -> tau");
  }
  try {
    if (python_involved) return sim::simulate(p.model, ctrl, task_fn, q, qd, o);
    py::gil_scoped_release release;
    return sim::simulate(p.model, ctrl, task_fn, q, qd, o);
  } catch (const sim::SimulationError& e) {
    raise(e);
  }
}

sim::Result run_kinematic(PyModel& p, const py::object& controller, const py::object& task, double t_end,
                          const Array& q0, const py::kwargs& kw) {
  const long n = p.model.n();
  const VectorXd q = vector_arg(q0, "q0", n);
  const sim::Options o = options_from(t_end, kw);
  bool python_involved = false;
  const sim::TaskFunction task_fn = task_from(task, python_involved);
  sim::VelocityFunction vel;
  if (py::isinstance<PyController>(controller)) {
    const auto& c = controller.cast<const PyController&>();
    if (!c.kinematic) throw py::type_error("controller: " + c.description + " is dynamic; use simulate");
    if (c.n != n)
      throw py::value_error("controller: built for " + std::to_string(c.n) + " joints, the model has " + std::to_string(n));
    vel = c.make_velocity();
  } else if (PyCallable_Check(controller.ptr())) {
    python_involved = true;
    py::function f = py::reinterpret_borrow<py::function>(controller);
    vel = [f, n](double t, const VectorXd& qq, const sim::Reference&, VectorXd& qd) { qd = call_python(f, n, t, qq, nullptr); };
  } else {
    throw py::type_error("controller: expected ClikControl or a callable (t, q) -> qd");
  }
  try {
    if (python_involved) return sim::simulate_kinematic(p.model, vel, task_fn, q, o);
    py::gil_scoped_release release;
    return sim::simulate_kinematic(p.model, vel, task_fn, q, o);
  } catch (const sim::SimulationError& e) {
    raise(e);
  }
}

std::string gains_text(double kp, double kv) {
  std::ostringstream os;
  os << "Kp=" << kp << ", Kv=" << kv;
  return os.str();
}

}  // namespace

void bind_sim(py::module_& m) {
  m.attr("SimulationError") = py::reinterpret_steal<py::object>(
      PyErr_NewException("nrplanar.SimulationError", PyExc_RuntimeError, nullptr));
  m.attr("SimulationError").attr("__doc__") =
      "The simulation could not reach t_end. Attributes: time (reached) [s], flag (CVODE's, 0 if not CVODE's), "
      "solver_message, partial_result (Result up to time).";

  py::class_<sim::Result>(m, "SimulationResult", "A simulation's trajectory at the output times; row k belongs to t[k].")
      .def_property_readonly("t", [](const sim::Result& r) { return VectorXd(r.t); }, "output times [s] (T,)")
      .def_property_readonly("q", [](const sim::Result& r) { return Eigen::MatrixXd(r.q); }, "joint angles [rad] (T, n)")
      .def_property_readonly("qd", [](const sim::Result& r) { return Eigen::MatrixXd(r.qd); }, "joint velocities [rad/s] (T, n)")
      .def_property_readonly("qdd", [](const sim::Result& r) { return Eigen::MatrixXd(r.qdd); },
                             "joint accelerations [rad/s^2] (T, n); (T, 0) for a kinematic run")
      .def_property_readonly("tau", [](const sim::Result& r) { return Eigen::MatrixXd(r.tau); },
                             "joint torques [N m] (T, n); (T, 0) for a kinematic run")
      .def_property_readonly("x", [](const sim::Result& r) { return Eigen::MatrixXd(r.x); }, "tip position [m] (T, 2)")
      .def_property_readonly("xd", [](const sim::Result& r) { return Eigen::MatrixXd(r.xd); }, "tip velocity [m/s] (T, 2)")
      .def_property_readonly("x_ref", [](const sim::Result& r) { return Eigen::MatrixXd(r.x_ref); },
                             "reference position [m] (T, 2), NaN without a task")
      .def_property_readonly("xd_ref", [](const sim::Result& r) { return Eigen::MatrixXd(r.xd_ref); },
                             "reference velocity [m/s] (T, 2), NaN without a task")
      .def_property_readonly("error", [](const sim::Result& r) { return Eigen::MatrixXd(r.error); },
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
            d["jacobian_evals"] = s.jacobian_evals;
            d["controller_calls"] = s.controller_calls;
            d["reinits"] = s.reinits;
            return d;
          },
          "the solver's counters (dict)")
      .def("__len__", [](const sim::Result& r) { return r.size(); })
      .def("__repr__", [](const sim::Result& r) {
        std::ostringstream os;
        os << "nrplanar.SimulationResult(" << r.size() << " samples";
        if (r.size() > 0) os << ", t = " << r.t(0) << " .. " << r.t(r.size() - 1) << " s";
        os << ", n = " << r.q.cols() << ", " << r.stats.steps << " steps, " << r.stats.rhs_evals << " rhs evals)";
        return os.str();
      });

  // Criteria
  py::class_<PyCriterion>(m, "Criterion", "A performance criterion w(q) with its analytic gradient.")
      .def("value", [](PyCriterion& c, const Array& q) { return c.evaluate(vector_arg(q, "q", c.n), nullptr); },
           py::arg("q"))
      .def(
          "gradient",
          [](PyCriterion& c, const Array& q) {
            VectorXd g(c.n);
            const double w = c.evaluate(vector_arg(q, "q", c.n), &g);
            return py::make_tuple(w, g);
          },
          "returns (w, dw/dq)", py::arg("q"))
      .def("__repr__", [](const PyCriterion& c) { return "nrplanar." + c.name; });
  m.def("Manipulability", [](const PyModel& p) {
    return make_criterion("Manipulability()", p.model.n(), Manipulability<double>(p.model));
  }, "Yoshikawa's manipulability sqrt(det(J J^T)).", py::arg("model"));
  m.def("ConditionNumber", [](const PyModel& p) {
    return make_criterion("ConditionNumber()", p.model.n(), ConditionNumber<double>(p.model));
  }, "Condition number sigma_max(J)/sigma_min(J) >= 1.", py::arg("model"));
  m.def("DynamicManipulability", [](const PyModel& p) {
    return make_criterion("DynamicManipulability()", p.model.n(), DynamicManipulability<double>(p.model));
  }, "Yoshikawa's dynamic manipulability sqrt(det(J H^-2 J^T)).", py::arg("model"));
  m.def("JointLimitDistance", [](const Array& q_min, const Array& q_max) {
    const long n = q_min.ndim() == 1 ? q_min.shape(0) : -1;
    if (n < 1) throw py::value_error("q_min: expected a non-empty vector, got shape " + shape_of(q_min));
    return make_criterion("JointLimitDistance()", n,
                          JointLimitDistance<double>(vector_arg(q_min, "q_min", n), vector_arg(q_max, "q_max", n)));
  }, "Liegeois' distance from the joint limits, 1/(2n) sum ((q - mid)/(max - min))^2 (descend it: negative gain).",
        py::arg("q_min"), py::arg("q_max"));

  // Tasks
  py::class_<PyTask>(m, "Task", "A built-in task: call it with t for (x_r, xd_r, xdd_r).")
      .def("__call__", [](const PyTask& task, double t) {
        sim::Reference r;
        task.fn(t, r);
        return py::make_tuple(Vector2d(r.x), Vector2d(r.xd), Vector2d(r.xdd));
      }, py::arg("t"))
      .def_property_readonly("duration", [](const PyTask& t) { return t.duration; },
                             "end time of the motion [s] (0 for a point or a circle)")
      .def("__repr__", [](const PyTask& t) { return t.description; });
  m.def("PointTask", [](const Array& x) { return make_task("nrplanar.PointTask()", PointTask<double>(point_arg(x, "x")), 0.0); },
        "A fixed point x [m].", py::arg("x"));
  m.def("LineTask", [](const Array& x0, const Array& x1, double T, double t0) {
    return make_task("nrplanar.LineTask()", LineTask<double>(point_arg(x0, "x0"), point_arg(x1, "x1"), T, t0), t0 + T);
  }, "Straight line x0 -> x1 [m] in T [s] from t0 [s], quintic timing (rest to rest).", py::arg("x0"), py::arg("x1"),
        py::arg("T"), py::arg("t0") = 0.0);
  m.def("CircleTask", [](const Array& centre, double radius, double omega, double theta0, double t0) {
    return make_task("nrplanar.CircleTask()", CircleTask<double>(point_arg(centre, "centre"), radius, omega, theta0, t0), 0.0);
  }, "Circle of the given centre [m] and radius [m] at angular velocity omega [rad/s].", py::arg("centre"),
        py::arg("radius"), py::arg("omega"), py::arg("theta0") = 0.0, py::arg("t0") = 0.0);
  m.def("SplinePathTask", [](const Array& points, double v, double t_ramp, double t0) {
    if (points.ndim() != 2 || points.shape(1) != 2)
      throw py::value_error("points: expected shape (m, 2), got " + shape_of(points));
    check_finite(points, "points");
    const Eigen::Matrix<double, 2, Eigen::Dynamic> P =
        Eigen::Map<const Eigen::Matrix<double, 2, Eigen::Dynamic>>(points.data(), 2, points.shape(0));
    SplinePathTask<double> path(P, v, t_ramp, t0);
    const double end = path.duration();
    return make_task("nrplanar.SplinePathTask(length=" + std::to_string(path.length()) + " m)", std::move(path), end);
  }, "Natural cubic spline through the points (m, 2) [m], travelled at constant path velocity v [m/s] with smooth "
     "start and stop of t_ramp [s] each.", py::arg("points"), py::arg("v"), py::arg("t_ramp"), py::arg("t0") = 0.0);

  // Controllers
  py::class_<PyController>(m, "Controller", "A built-in controller; it runs in C++, without Python in the loop.")
      .def_property_readonly("kinematic", [](const PyController& c) { return c.kinematic; },
                             "True for ClikControl (its output is qd, for simulate_kinematic)")
      .def(
          "__call__",
          [](const PyController& c, double t, const Array& q, const py::object& qd, const py::object& task) {
            bool python_task = false;
            const sim::TaskFunction task_fn = task_from(task, python_task);
            sim::Reference ref;
            if (task_fn) task_fn(t, ref);
            const VectorXd qv = vector_arg(q, "q", c.n);
            VectorXd out = VectorXd::Zero(c.n);
            if (c.kinematic) {
              c.make_velocity()(t, qv, ref, out);
            } else {
              if (qd.is_none()) throw py::value_error("qd: a dynamic controller needs the joint velocities");
              c.make()(t, qv, VectorXd(vector_arg(py::cast<Array>(qd), "qd", c.n)), ref, out);
            }
            return out;
          },
          R"doc(The controller's output for one state: tau [N m] (dynamic) or qd [rad/s] (kinematic; qd unused),
with the reference of `task` at t (None: zero reference). A fresh copy of the controller is used.)doc",
          py::arg("t"), py::arg("q"), py::arg("qd") = py::none(), py::arg("task") = py::none())
      .def("__repr__", [](const PyController& c) { return c.description; });
  m.def("PdGravityControl", [](const PyModel& p, const Array& q_ref, double kp, double kd) {
    const long n = p.model.n();
    return dynamic_controller("nrplanar.PdGravityControl(" + gains_text(kp, kd) + ")", n,
                              PdGravityControl<double>(p.model, vector_arg(q_ref, "q_ref", n), kp, kd));
  }, "tau = Kp (q_ref - q) - Kd qd + g(q).", py::arg("model"), py::arg("q_ref"), py::arg("Kp") = 100.0,
        py::arg("Kd") = 20.0);
  m.def("ComputedTorqueControl", [](const PyModel& p, const Array& q_ref, double kp, double kv) {
    const long n = p.model.n();
    return dynamic_controller("nrplanar.ComputedTorqueControl(" + gains_text(kp, kv) + ")", n,
                              ComputedTorqueControl<double>(p.model, vector_arg(q_ref, "q_ref", n), kp, kv));
  }, "tau = H (Kv (0 - qd) + Kp (q_ref - q)) + h + B qd + g: joint-space computed torque to a set point.",
        py::arg("model"), py::arg("q_ref"), py::arg("Kp") = 100.0, py::arg("Kv") = 20.0);
  m.def("PseudoinverseControl", [](const PyModel& p, double kp, double kv, double null_damping,
                                   const py::object& criterion, double criterion_gain, double singular_tolerance) {
    const long n = p.model.n();
    return dynamic_controller("nrplanar.PseudoinverseControl(" + gains_text(kp, kv) + ")", n,
                              PseudoinverseControl<double>(p.model, gains(kp, kv),
                                                           null_term(null_damping, criterion, criterion_gain, n),
                                                           singular_tolerance));
  }, R"doc(The paper's control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g,
plus (I - J^+ J)(-null_damping qd + criterion_gain grad criterion) in the joint accelerations.)doc",
        py::arg("model"), py::arg("Kp") = 100.0, py::arg("Kv") = 20.0, py::arg("null_damping") = 0.0,
        py::arg("criterion") = py::none(), py::arg("criterion_gain") = 0.0, py::arg("singular_tolerance") = 1e-6);
  m.def("DampedLeastSquaresControl", [](const PyModel& p, double kp, double kv, double epsilon, double lambda_max,
                                        double null_damping, const py::object& criterion, double criterion_gain) {
    const long n = p.model.n();
    return dynamic_controller("nrplanar.DampedLeastSquaresControl(" + gains_text(kp, kv) + ")", n,
                              DampedLeastSquaresControl<double>(p.model, gains(kp, kv), epsilon, lambda_max,
                                                                null_term(null_damping, criterion, criterion_gain, n)));
  }, "Control (16) with the damped least-squares inverse (variable damping below sigma_min = epsilon).",
        py::arg("model"), py::arg("Kp") = 100.0, py::arg("Kv") = 20.0, py::arg("epsilon") = 0.05,
        py::arg("lambda_max") = 0.1, py::arg("null_damping") = 0.0, py::arg("criterion") = py::none(),
        py::arg("criterion_gain") = 0.0);
  m.def("OperationalSpaceControl", [](const PyModel& p, double kp, double kv, double null_damping,
                                      const py::object& criterion, double criterion_gain) {
    const long n = p.model.n();
    return dynamic_controller("nrplanar.OperationalSpaceControl(" + gains_text(kp, kv) + ")", n,
                              OperationalSpaceControl<double>(p.model, gains(kp, kv),
                                                              null_term(null_damping, criterion, criterion_gain, n)));
  }, "Operational-space control with the dynamically consistent (inertia-weighted) pseudoinverse.", py::arg("model"),
        py::arg("Kp") = 100.0, py::arg("Kv") = 20.0, py::arg("null_damping") = 0.0, py::arg("criterion") = py::none(),
        py::arg("criterion_gain") = 0.0);
  m.def("MinimumTorqueControl", [](const PyModel& p, double kp, double kv, double damping) {
    return dynamic_controller("nrplanar.MinimumTorqueControl(" + gains_text(kp, kv) + ")", p.model.n(),
                              MinimumTorqueControl<double>(p.model, gains(kp, kv), damping));
  }, "The least-norm torque that realises the task acceleration of (16); damping acts in the null space.",
        py::arg("model"), py::arg("Kp") = 100.0, py::arg("Kv") = 20.0, py::arg("damping") = 0.0);
  m.def("ClikControl", [](const PyModel& p, double K, const py::object& criterion, double criterion_gain,
                          double damping) {
    const long n = p.model.n();
    PyController c;
    c.description = "nrplanar.ClikControl(K=" + std::to_string(K) + ")";
    c.n = n;
    c.kinematic = true;
    const ClikControl<double> prototype(p.model, K, null_term(0.0, criterion, criterion_gain, n), damping);
    c.make_velocity = [prototype]() -> sim::VelocityFunction {
      auto k = std::make_shared<ClikControl<double>>(prototype);
      return [k](double t, const VectorXd& q, const sim::Reference& r, VectorXd& qd) { k->compute(t, q, r, qd); };
    };
    return c;
  }, R"doc(Closed-loop inverse kinematics for simulate_kinematic: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z,
z = criterion_gain grad criterion; damping > 0 uses the damped least-squares inverse.)doc",
        py::arg("model"), py::arg("K") = 10.0, py::arg("criterion") = py::none(), py::arg("criterion_gain") = 0.0,
        py::arg("damping") = 0.0);

  m.def("simulate", &run_dynamic, R"doc(Dynamic closed-loop simulation with CVODE: returns a Result.

model, controller (a built-in controller, or a callable (t, q, qd) -> tau), task (None, a built-in task, or a
callable t -> (x, xd, xdd)), t_end [s], q0 [rad] (n,), qd0 [rad/s] (n,).
Options: method ('adams' or 'bdf'), t0, rtol, atol, max_step, dt (output interval), output_times, max_steps,
control_period (> 0: sampled controller with zero-order hold), observer (a callable (t, q, x, steps) called after
every output sample; returning False stops the run with SimulationError and the partial result).
A Python controller's exception propagates as itself with .partial_result; a solver failure raises
nrplanar.SimulationError with .partial_result, .time, .flag, .solver_message.)doc",
        py::arg("model"), py::arg("controller"), py::arg("task"), py::arg("t_end"), py::arg("q0"), py::arg("qd0"));
  m.def("simulate_kinematic", &run_kinematic, R"doc(Kinematic closed-loop simulation (state q, input qd): returns a Result.

controller: ClikControl or a callable (t, q) -> qd; other arguments and options as for simulate.)doc",
        py::arg("model"), py::arg("controller"), py::arg("task"), py::arg("t_end"), py::arg("q0"));
}

}  // namespace nrplanar::python
