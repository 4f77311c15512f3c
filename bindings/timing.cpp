// Time-optimal motion along a path: the spline joint path, TOPP-RA and the redundancy-aware joint path.
#include <nrplanar/timing/redundant_path.hpp>
#include <nrplanar/timing/timed_path.hpp>

#include "bindings.hpp"

namespace nrplanar::python {

namespace {

using Path = JointPath<double>;
using TimingResult = TimeOptimalResult<double>;
using Redundant = RedundantTiming<Eigen::Dynamic>;
using Timed = TimedPath<double>;

PathLimits<double> limits_args(const py::object& qd_max, const py::object& qdd_max, const py::object& tau_max, long n);
TimeOptimalOptions timing_args(int grid, const std::string& discretization, double sd_start, double sd_end);

/// A (k,) float64 argument of finite values.
Eigen::VectorXd knots_arg(const Array& s, const char* name) {
  s.require_real(name);
  if (s.ndim() != 1) throw py::value_error(std::string(name) + ": expected shape (k,), got " + shape_of(s));
  check_finite(s, name);
  return Eigen::Map<const Eigen::VectorXd>(s.data(), s.shape(0));
}

/// A (k, n) float64 argument of finite values, k or n = -1 for any.
Eigen::MatrixXd rows_arg(const Array& Q, const char* name, long k, long n = -1) {
  Q.require_real(name);
  if (Q.ndim() != 2 || (k >= 0 && Q.shape(0) != k) || (n >= 0 && Q.shape(1) != n))
    throw py::value_error(std::string(name) + ": expected shape (" + (k >= 0 ? std::to_string(k) : std::string("m")) + ", " +
                          (n >= 0 ? std::to_string(n) : std::string("n")) + "), got " + shape_of(Q));
  check_finite(Q, name);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(Q.data(), Q.shape(0), Q.shape(1));
}

SplineEnd end_arg(const std::string& end) {
  if (end == "not-a-knot") return SplineEnd::not_a_knot;
  if (end == "natural") return SplineEnd::natural;
  throw py::value_error("end: got '" + end + "'; allowed values: not-a-knot, natural");
}

/// A per-joint limit: None (no limit) or n numbers, checked later by the catalog (> 0).
Eigen::VectorXd limit_arg(const py::object& v, const char* name, long n) {
  if (v.is_none()) return Eigen::VectorXd();
  const Array a = py::cast<Array>(v);
  return vector_arg(a, name, n);
}

Discretization discretization_arg(const std::string& d) {
  if (d == "interpolation") return Discretization::interpolation;
  if (d == "collocation") return Discretization::collocation;
  throw py::value_error("discretization: got '" + d + "'; allowed values: collocation, interpolation");
}

/// The path evaluated at every s: q, q' or q'' (derivative 0, 1, 2), shape (n,) or (m, n).
py::array_t<double> path_call(const Path& p, const Array& s, int derivative) {
  if (derivative < 0 || derivative > 2) throw py::value_error("derivative: must be 0, 1 or 2, got " + std::to_string(derivative));
  s.require_real("s");
  if (s.ndim() > 1) throw py::value_error("s: expected a number or shape (m,), got " + shape_of(s));
  check_finite(s, "s");
  const long n = p.n(), m = s.ndim() == 0 ? 1 : s.shape(0);
  Output out(s.ndim() == 0 ? -1 : m, {n});
  Eigen::VectorXd v[3] = {Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (long i = 0; i < m; ++i) {
    p.eval(s.data()[i], v[0], v[1], v[2]);
    out.set(i, v[derivative]);
  }
  return out.array();
}

PathLimits<double> limits_args(const py::object& qd_max, const py::object& qdd_max, const py::object& tau_max, long n) {
  PathLimits<double> limits;
  limits.qd_max = limit_arg(qd_max, "qd_max", n);
  limits.qdd_max = limit_arg(qdd_max, "qdd_max", n);
  limits.tau_max = limit_arg(tau_max, "tau_max", n);
  return limits;
}

TimeOptimalOptions timing_args(int grid, const std::string& discretization, double sd_start, double sd_end) {
  TimeOptimalOptions options;
  options.grid = grid;
  options.discretization = discretization_arg(discretization);
  options.sd_start = sd_start;
  options.sd_end = sd_end;
  return options;
}

}  // namespace

void bind_timing(py::module_& m) {
  // A ParameterError (bind_catalog runs first) that also says where along the path: .s and .grid_index.
  static PyObject* infeasible = PyErr_NewExceptionWithDoc(
      "nrplanar._nrplanar.InfeasiblePathError",
      "Limits that a path cannot meet: .field the limit at fault ('tau_max', 'qdd_max', or 'path'), .index the "
      "joint (None: no single joint), .s the path parameter and .grid_index the grid point where it fails.",
      m.attr("ParameterError").ptr(), nullptr);
  m.attr("InfeasiblePathError") = py::reinterpret_borrow<py::object>(infeasible);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InfeasiblePathError& e) {
      py::object err = py::reinterpret_borrow<py::object>(infeasible)(e.what());
      err.attr("kind") = py::none();
      err.attr("field") = e.field();
      err.attr("index") = e.index() >= 0 ? py::object(py::int_(e.index())) : py::object(py::none());
      err.attr("s") = e.s();
      err.attr("grid_index") = e.grid_index();
      PyErr_SetObject(infeasible, err.ptr());
    }
  });

  py::class_<Path>(m, "JointPath",
                   "A path q(s) through waypoints Q (k, n) at increasing s (k,): a cubic spline per joint, not-a-knot "
                   "ends as scipy.interpolate.CubicSpline's default (or natural).")
      .def(py::init([](const Array& s, const Array& Q, const std::string& end) {
             const Eigen::VectorXd sv = knots_arg(s, "s");
             return Path(sv, rows_arg(Q, "Q", sv.size()), end_arg(end));
           }),
           py::arg("s"), py::arg("Q"), py::kw_only(), py::arg("end") = "not-a-knot")
      .def("__call__", &path_call, py::arg("s"), py::arg("derivative") = 0,
           "q(s), q'(s) or q''(s) (derivative 0, 1, 2): shape (n,) for a number, (m, n) for m values of s.")
      .def_property_readonly("n", &Path::n, "number of joints")
      .def_property_readonly("knots", [](const Path& p) { return Eigen::VectorXd(p.knots()); }, "s of the waypoints");

  py::class_<TimingResult>(m, "TimeOptimalResult",
                           "The time-optimal motion along a path, sampled at the grid points (row i at s[i]); "
                           "s_ddot is constant between grid points.")
      .def_readonly("duration", &TimingResult::duration, "traversal time [s]")
      .def_property_readonly("t", [](const TimingResult& r) { return r.t; }, "time at each grid point [s] (grid+1,)")
      .def_property_readonly("s", [](const TimingResult& r) { return r.s; }, "grid points (grid+1,)")
      .def_property_readonly("sd", [](const TimingResult& r) { return r.sd; }, "the profile s_dot(s) [1/s] (grid+1,)")
      .def_property_readonly("sdd", [](const TimingResult& r) { return r.sdd; },
                             "s_ddot of the interval that starts at s[i] (the last: of the last interval) (grid+1,)")
      .def_property_readonly("mvc", [](const TimingResult& r) { return r.mvc; },
                             "maximum velocity curve: the largest s_dot some s_ddot admits at s[i] (inf: unbounded)")
      .def_property_readonly(
          "controllable",
          [](const TimingResult& r) {
            Eigen::MatrixXd c(r.s.size(), 2);
            c << r.controllable_lo, r.controllable_hi;
            return c;
          },
          "the controllable sets: from s_dot in [lo, hi] at s[i] the end is reachable (grid+1, 2)")
      .def_property_readonly("q", [](const TimingResult& r) { return r.q; }, "joint angles [rad] (grid+1, n)")
      .def_property_readonly("qd", [](const TimingResult& r) { return r.qd; }, "joint velocities [rad/s] (grid+1, n)")
      .def_property_readonly("qdd", [](const TimingResult& r) { return r.qdd; },
                             "joint accelerations [rad/s^2] (grid+1, n)")
      .def_property_readonly("tau", [](const TimingResult& r) { return r.tau; }, "joint torques [N m] (grid+1, n)")
      .def_readonly("friction_iterations", &TimingResult::friction_iterations,
                    "linearisations of the viscous friction torque solved (0 without friction)")
      .def("__repr__", [](const TimingResult& r) {
        return "nrplanar.TimeOptimalResult(duration=" + detail::num(r.duration) + " s, grid=" +
               std::to_string(r.s.size() - 1) + ")";
      });

  py::class_<Timed>(m, "TimedPath",
                    "A time-optimal motion at any time: the joint path q(s) with the timing s(t) of its "
                    "TimeOptimalResult, waiting at the start before t0 and at the end after duration. Called with t "
                    "[s] it gives the tip reference (x, xd, xdd), so it can be simulate()'s task.")
      .def(py::init([](PyModel& p, const Path& path, const TimingResult& r, double t0) {
             return Timed(p.model, path, r, t0);
           }),
           py::arg("model"), py::arg("path"), py::arg("result"), py::arg("t0") = 0.0)
      .def(
          "__call__",
          [](const Timed& timed, double t) {
            TaskReference<double> ref;
            timed(t, ref);
            return py::make_tuple(Eigen::Vector2d(ref.x), Eigen::Vector2d(ref.xd), Eigen::Vector2d(ref.xdd));
          },
          "the tip reference at t [s]: (x [m], xd [m/s], xdd [m/s^2]), each (2,)", py::arg("t"))
      .def(
          "joint_reference",
          [](const Timed& timed, double t) {
            Eigen::VectorXd q, qd, qdd;
            q = timed.q_r(t);
            qd.resize(q.size());
            qdd.resize(q.size());
            timed.joint_reference(t, q, qd, qdd);
            return py::make_tuple(q, qd, qdd);
          },
          "the joint reference at t [s]: (q [rad], qd [rad/s], qdd [rad/s^2]), each (n,)", py::arg("t"))
      .def(
          "path_state",
          [](const Timed& timed, double t) {
            double s, sd, sdd;
            timed.path_state(t, s, sd, sdd);
            return py::make_tuple(s, sd, sdd);
          },
          "(s, s_dot, s_ddot) at t [s]", py::arg("t"))
      .def_property_readonly("duration", &Timed::duration, "end time of the motion, t0 + the traversal time [s]");

  m.def(
      "time_optimal",
      [](PyModel& p, const Array& s, const Array& Q, const py::object& qd_max, const py::object& qdd_max,
         const py::object& tau_max, int grid, const std::string& discretization, double sd_start, double sd_end) {
        const long n = p.model.n();
        const Eigen::VectorXd sv = knots_arg(s, "s");
        const Path path(sv, rows_arg(Q, "Q", sv.size(), n));
        const PathLimits<double> limits = limits_args(qd_max, qdd_max, tau_max, n);
        const TimeOptimalOptions options = timing_args(grid, discretization, sd_start, sd_end);
        py::gil_scoped_release release;
        return time_optimal(p.model, path, limits, options);
      },
      R"doc(The fastest motion along the joint path through the waypoints Q (k, n) at s (k,), increasing, under
per-joint limits |qd| <= qd_max [rad/s], |qdd| <= qdd_max [rad/s^2], |tau| <= tau_max [N m] (None: no limit; tau
through the model, friction included), from rest to rest (sd_start, sd_end), by reachability analysis (TOPP-RA).

The path is the not-a-knot cubic spline through the waypoints (scipy.interpolate.CubicSpline's default); the grid
has `grid` intervals, uniform in s. discretization: "interpolation" (limits at both ends of every interval) or
"collocation" (at its start). Raises InfeasiblePathError (a ParameterError with .field, .index, .s, .grid_index) where
the limits fail along the path.)doc",
      py::arg("model"), py::arg("s"), py::arg("Q"), py::kw_only(), py::arg("qd_max") = py::none(),
      py::arg("qdd_max") = py::none(), py::arg("tau_max") = py::none(), py::arg("grid") = 1000,
      py::arg("discretization") = "interpolation", py::arg("sd_start") = 0.0, py::arg("sd_end") = 0.0);

  py::class_<Redundant>(m, "RedundantTiming",
                        "The fastest joint path along a tip path that a smooth self-motion gives, and the "
                        "minimum-norm joint path, each timed optimally.")
      .def_readonly("duration_min_norm", &Redundant::duration_min_norm, "duration of the minimum-norm path [s]")
      .def_readonly("duration", &Redundant::duration, "duration of the optimised path [s] (<= duration_min_norm)")
      .def_property_readonly("saving", [](const Redundant& r) { return 1 - r.duration / r.duration_min_norm; },
                             "1 - duration / duration_min_norm")
      .def_readonly("parameters", &Redundant::parameters, "self-motion parameters p[k n + j] (n basis,)")
      .def_readonly("path", &Redundant::path, "the optimised joint path (JointPath)")
      .def_readonly("path_min_norm", &Redundant::path_min_norm, "the minimum-norm joint path (JointPath)")
      .def_readonly("result", &Redundant::result, "time-optimal motion along the optimised path")
      .def_readonly("result_min_norm", &Redundant::result_min_norm, "time-optimal motion along the minimum-norm path")
      .def_readonly("tip_error", &Redundant::tip_error, "largest tip distance from the tip path along either path [m]")
      .def_readonly("iterations", &Redundant::iterations, "quasi-Newton iterations")
      .def_readonly("evaluations", &Redundant::evaluations, "durations evaluated")
      .def("__repr__", [](const Redundant& r) {
        return "nrplanar.RedundantTiming(duration=" + detail::num(r.duration) + " s, minimum norm " +
               detail::num(r.duration_min_norm) + " s)";
      });

  m.def(
      "time_optimal_redundant",
      [](PyModel& p, const Array& points, const Array& q0, const py::object& qd_max, const py::object& qdd_max,
         const py::object& tau_max, int grid, const std::string& discretization, int basis, int waypoints,
         int iterations) {
        const long n = p.model.n();
        const Eigen::MatrixXd P = rows_arg(points, "points", -1, 2);
        const PathLimits<double> limits = limits_args(qd_max, qdd_max, tau_max, n);
        const TimeOptimalOptions timing = timing_args(grid, discretization, 0.0, 0.0);
        NullSpaceOptions options;
        options.basis = basis;
        options.waypoints = waypoints;
        options.iterations = iterations;
        const Eigen::VectorXd start = vector_arg(q0, "q0", n);
        py::gil_scoped_release release;
        const Eigen::Matrix<double, 2, Eigen::Dynamic> pts = P.transpose();
        return redundancy_aware_timing(p.model, spline_through(pts), start, limits, timing, options);
      },
      R"doc(Time-optimal motion of a redundant arm along the tip path through `points` (m, 2) [m] (the natural cubic
spline in chord length, as SplinePathTask), with the joint path chosen for speed: the minimum-norm closed-loop
inverse kinematics solution from q0 (n,) plus a self-motion of `basis` Bernstein polynomials per joint, optimised by
BFGS with the exact gradient of the duration (forward AutoDiff through the construction and TOPP-RA). Limits as in
time_optimal. Returns a RedundantTiming: both paths, their durations and motions; never slower than minimum norm.)doc",
      py::arg("model"), py::arg("points"), py::arg("q0"), py::kw_only(), py::arg("qd_max") = py::none(),
      py::arg("qdd_max") = py::none(), py::arg("tau_max") = py::none(), py::arg("grid") = 1000,
      py::arg("discretization") = "interpolation", py::arg("basis") = 6, py::arg("waypoints") = 2001,
      py::arg("iterations") = 40);
}

}  // namespace nrplanar::python
