// The regressor, the base parameters and the least-squares identification: nrplanar.regressor, base_parameters,
// standard_parameters, parameter_names, base_map, identify, Identification and ExcitationError.
#include "bindings.hpp"

#include <nrplanar/identification.hpp>

#include <iomanip>
#include <sstream>

namespace nrplanar::python {

namespace {

/// friction=None: the entries of the model's own B; otherwise "none", "diagonal" or "full".
Friction friction_layout(const PyModel& p, const py::object& friction) {
  if (friction.is_none()) return p.model.friction();
  if (!py::isinstance<py::str>(friction))
    throw py::type_error("friction: expected None, 'none', 'diagonal' or 'full', got " +
                         py::str(py::type::of(friction)).cast<std::string>());
  const std::string f = friction.cast<std::string>();
  if (f == "none") return Friction::none;
  if (f == "diagonal") return Friction::diagonal;
  if (f == "full") return Friction::full;
  throw py::value_error("friction: expected None, 'none', 'diagonal' or 'full', got '" + f + "'");
}

constexpr const char* friction_doc =
    "friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'\n"
    "(B_ij, i <= j).";

/// A (k, n) float64 array of samples as a row-major Eigen map; ValueError names the argument.
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> samples_arg(const Array& a,
                                                                                                  const char* name,
                                                                                                  long n) {
  a.require_real(name);
  if (a.ndim() != 2 || a.shape(1) != n)
    throw py::value_error(std::string(name) + ": expected shape (k, " + std::to_string(n) + "), got " + shape_of(a));
  return {a.data(), a.shape(0), n};
}

std::string repr(const Identification& id) {
  std::ostringstream os;
  os << "nrplanar.Identification(" << id.samples << " samples, sigma=" << std::setprecision(4) << id.sigma
     << " N m, condition=" << id.condition << ")\n";
  os << "  parameter       estimate     std error\n";
  for (std::size_t j = 0; j < id.names.size(); ++j)
    os << "  " << std::left << std::setw(12) << id.names[j] << std::right << std::setw(13) << std::setprecision(6)
       << id.theta(long(j)) << std::setw(14) << std::setprecision(3) << id.std_error(long(j)) << "\n";
  std::string s = os.str();
  s.pop_back();
  return s;
}

}  // namespace

void bind_identification(py::module_& m) {
  py::object excitation_error = py::reinterpret_steal<py::object>(
      PyErr_NewException("nrplanar.ExcitationError", PyExc_ValueError, nullptr));
  excitation_error.attr("__doc__") =
      "The samples do not identify every base parameter (the stacked regressor is rank deficient); a ValueError.\n"
      ".unexcited lists the names of the base parameters in the combinations the samples cannot see.";
  m.attr("ExcitationError") = excitation_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ExcitationError& e) {
      const py::object type = py::module_::import("nrplanar._nrplanar").attr("ExcitationError");
      py::object exc = type(e.what());
      exc.attr("unexcited") = e.unexcited();
      PyErr_SetObject(type.ptr(), exc.ptr());
    }
  });

  m.def(
      "regressor",
      [](PyModel& p, const Array& q, const Array& qd, const Array& qdd, const py::object& friction, bool standard) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&qdd, "qdd"}}, n);
        RegressorData<double> rd(p.model, friction_layout(p, friction));
        Output out(s.batch(), {n, standard ? rd.p : rd.pb});
        const auto row = [&](long i) {
          if (standard)
            out.set(i, regressor(p.model, rd, s(0, i), s(1, i), s(2, i)));
          else
            out.set(i, base_regressor(p.model, rd, s(0, i), s(1, i), s(2, i)));
        };
        if (s.batch() < 0) {
          row(0);
        } else {
          py::gil_scoped_release release;
          for (long i = 0; i < s.batch(); ++i) row(i);
        }
        return out.array();
      },
      (std::string(R"doc(The regressor Y (n, p): tau = Y @ theta = rnea(model, q, qd, qdd), O(n^2).

By default the base (minimal, identifiable) parameters theta = base_parameters(model), p = 2n (2n - 1 for g0 = 0)
plus the friction entries; standard=True gives the standard parameters theta = standard_parameters(model),
p = 3n + 1 plus friction. Columns in the order of parameter_names(model). Only model.L, model.g0 and n enter Y.
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].
)doc") + friction_doc +
       "\nBatch: any argument of shape (k, n) gives Y of shape (k, n, p), computed in C++ without the GIL.")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("qdd"), py::kw_only(), py::arg("friction") = py::none(),
      py::arg("standard") = false);

  m.def(
      "base_parameters",
      [](PyModel& p, const py::object& friction) {
        RegressorData<double> rd(p.model, friction_layout(p, friction));
        return Eigen::VectorXd(base_parameters(p.model, rd));
      },
      (std::string(R"doc(The base parameters theta (p,) of the model, with regressor(model, q, qd, qdd) @ theta == rnea.

ZZR_i = I_i + m_i Lc_i^2 + L_i^2 M_i+ [kg m^2] and MXR_i = m_i Lc_i + L_i M_i+ [kg m] (M_i+: the mass outboard of
joint i+1, load included; MXR_0 only with gravity), then the friction entries [N m s/rad]. Names: parameter_names.
)doc") + friction_doc + " ValueError when B has entries the layout leaves out.")
          .c_str(),
      py::arg("model"), py::kw_only(), py::arg("friction") = py::none());

  m.def(
      "standard_parameters",
      [](PyModel& p, const py::object& friction) {
        RegressorData<double> rd(p.model, friction_layout(p, friction));
        return Eigen::VectorXd(standard_parameters(p.model, rd));
      },
      (std::string(R"doc(The standard parameters theta (p,), with regressor(model, q, qd, qdd, standard=True) @ theta == rnea.

ZZ_i = I_i + m_i Lc_i^2 [kg m^2], MX_i = m_i Lc_i [kg m], M_i = m_i [kg], m_load [kg], then the friction entries.
)doc") + friction_doc)
          .c_str(),
      py::arg("model"), py::kw_only(), py::arg("friction") = py::none());

  m.def(
      "parameter_names",
      [](PyModel& p, const py::object& friction, bool standard) {
        const RegressorData<double> rd(p.model, friction_layout(p, friction));
        return standard ? rd.standard_names() : rd.base_names();
      },
      (std::string(R"doc(Names of the base (or, standard=True, the standard) parameters, in the order of the columns of regressor:
'ZZR[0]', ..., 'MXR[0]', ..., 'B[0,0]', ... (standard: 'ZZ[i]', 'MX[i]', 'M[i]', 'm_load', 'B[i,j]'); 0-based links.
)doc") + friction_doc)
          .c_str(),
      py::arg("model"), py::kw_only(), py::arg("friction") = py::none(), py::arg("standard") = false);

  m.def(
      "base_map",
      [](PyModel& p, const py::object& friction) {
        const RegressorData<double> rd(p.model, friction_layout(p, friction));
        return base_map(p.model, rd);
      },
      (std::string(R"doc(The linear map K (pb, p) from the standard to the base parameters: base = K @ standard, and
regressor(standard=True) == regressor() @ K. It depends on the lengths L only.
)doc") + friction_doc)
          .c_str(),
      py::arg("model"), py::kw_only(), py::arg("friction") = py::none());

  py::class_<Identification>(m, "Identification", "The least-squares estimate of the base parameters (nrplanar.identify).")
      .def_readonly("names", &Identification::names, "base parameter names (p), as parameter_names(model)")
      .def_readonly("theta", &Identification::theta, "estimates (p,) [kg m^2, kg m, N m s/rad]")
      .def_readonly("std_error", &Identification::std_error, "standard errors (p,), sqrt(diag(covariance))")
      .def_readonly("covariance", &Identification::covariance, "sigma^2 (W^T W)^-1 (p, p)")
      .def_readonly("sigma", &Identification::sigma, "residual standard deviation [N m]")
      .def_readonly("condition", &Identification::condition,
                    "condition number of the stacked regressor W with unit-norm columns")
      .def_readonly("samples", &Identification::samples, "number of samples k")
      .def("__repr__", &repr);

  m.def(
      "identify",
      [](PyModel& p, const py::object& q, const py::object& qd, const py::object& qdd, const py::object& tau,
         const py::object& friction) {
        const long n = p.model.n();
        const bool run = qd.is_none() && qdd.is_none() && tau.is_none() && py::hasattr(q, "tau");
        if (!run && (qd.is_none() || qdd.is_none() || tau.is_none()))
          throw py::type_error("identify: give q, qd, qdd and tau as arrays (k, n), or a Result of nrplanar.simulate");
        const auto get = [&](const py::object& given, const char* name) {
          return py::cast<Array>(run ? q.attr(name) : given);
        };
        const Array Q = get(q, "q"), Qd = get(qd, "qd"), Qdd = get(qdd, "qdd"), T = get(tau, "tau");
        const auto mq = samples_arg(Q, "q", n), mqd = samples_arg(Qd, "qd", n), mqdd = samples_arg(Qdd, "qdd", n),
                   mt = samples_arg(T, "tau", n);
        const Friction layout = friction_layout(p, friction);
        py::gil_scoped_release release;
        return identify(p.model, layout, mq, mqd, mqdd, mt);
      },
      (std::string(R"doc(Least-squares identification of the base parameters from k samples of a run: returns an Identification.

q, qd, qdd, tau: arrays (k, n) of joint angles [rad], velocities [rad/s], accelerations [rad/s^2] and measured
torques [N m]; or q = a Result of nrplanar.simulate (its q, qd, qdd, tau are used). Only model.L and model.g0 are
used (known geometry). The estimate minimises |W theta - y| over the stacked regressor W (kn, p); the standard
errors are sqrt(diag(sigma^2 (W^T W)^-1)) with the residual variance sigma^2 (independent torque errors of equal
variance). Raises ExcitationError (a ValueError) naming the base parameters that the samples do not identify, and
ValueError for a wrong shape, a non-finite sample or too few samples.
)doc") + friction_doc)
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd") = py::none(), py::arg("qdd") = py::none(),
      py::arg("tau") = py::none(), py::kw_only(), py::arg("friction") = py::none());
}

}  // namespace nrplanar::python
