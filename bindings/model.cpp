// nrplanar.Model and the paper's two M-files, kinmodel and dynmodel.
#include "bindings.hpp"
#include "kinds.hpp"

#include <iomanip>
#include <sstream>

namespace nrplanar::python {

namespace {

/// The arm's size from the keywords of a link-by-link arm: that of L (so that B may be a number or a diagonal).
long arm_size(const py::dict& kw) {
  if (!kw.contains("L") || kw["L"].is_none()) return -1;
  const py::array_t<double> L = real_array(kw["L"], "L");
  if (L.ndim() != 1 || L.shape(0) < 1) throw py::value_error("L: expected a non-empty vector, got shape " + shape_text(L));
  return L.shape(0);
}

/// MemoryError for an arm whose parameters do not fit: its friction matrix B alone is n x n.
[[noreturn]] void throw_too_large(long n) {
  const double bytes = 8.0 * n * n;
  throw OutOfMemory("a model of n = " + std::to_string(n) + " joints does not fit in memory (its friction matrix B "
                    "alone, n x n, needs " + detail::num(bytes / 1e9) + " GB)");
}

PyModel model_from(const py::dict& kw) {
  Context ctx;
  ctx.n = arm_size(kw);
  py::dict specs;
  const ArmParams<double> p = params_from<ArmParams<double>>(kw, ctx, specs);
  try {
    return PyModel(Modeld(p));
  } catch (const ParameterError& e) {
    raise_parameter_error("Model", e);
  } catch (const std::bad_alloc&) {
    throw_too_large(p.L.size());
  }
}

PyModel uniform_from(const py::dict& kw) {
  py::dict specs;
  const UniformArmParams<double> u = params_from<UniformArmParams<double>>(kw, Context{}, specs);
  try {
    return PyModel(Modeld::uniform(u));
  } catch (const std::bad_alloc&) {
    throw_too_large(u.n);
  }
}

/// A docstring from a kind's table: the summary, then a line per parameter with its unit, range and default.
template <typename P>
std::string doc_of() {
  std::ostringstream os;
  os << P::kind.summary << "\n\nParameters\n----------\n";
  for (const auto& f : catalog::describe<P>()) {
    os << f.name << " : " << catalog::type_name(f.type);
    if (!f.unit.empty()) os << " [" << f.unit << "]";
    if (!f.range.text().empty()) os << ", " << f.range.text();
    os << (f.has_default ? "" : ", required") << "\n    " << f.doc << "\n";
  }
  return os.str();
}

std::string repr(const Modeld& m) {
  std::ostringstream os;
  os << "nrplanar.Model(n=" << m.n() << ", m_load=" << m.m_load() << " kg, g0=" << m.g0() << " m/s^2)\n";
  os << "  link      L [m]     Lc [m]     m [kg]  I [kg m^2]   B_ii [N m s]\n";
  for (int i = 0; i < m.n(); ++i)
    os << std::setw(6) << i + 1 << std::setw(11) << m.L()(i) << std::setw(11) << m.Lc()(i) << std::setw(11)
       << m.m()(i) << std::setw(12) << m.I()(i) << std::setw(15) << m.B()(i, i) << "\n";
  if (!m.B().isDiagonal()) os << "  (B has off-diagonal terms)\n";
  std::string s = os.str();
  s.pop_back();
  return s;
}

}  // namespace

void bind_model(py::module_& m) {
  Entry links = entry<ArmParams<double>>("arm");
  links.build = [](const py::object&, const py::dict& kw) { return py::cast(model_from(kw)); };
  links.check = [](long, const py::dict& kw) {
    Context ctx;
    ctx.n = arm_size(kw);
    py::dict specs;
    return params_to_python(params_from<ArmParams<double>>(kw, ctx, specs), specs);
  };
  registry().push_back(std::move(links));
  Entry uniform = entry<UniformArmParams<double>>("arm");
  uniform.build = [](const py::object&, const py::dict& kw) { return py::cast(uniform_from(kw)); };
  registry().push_back(std::move(uniform));

  static const std::string model_doc = doc_of<ArmParams<double>>() + "\nInvalid values raise nrplanar.ParameterError "
                                        "(a ValueError) naming the parameter and the index.";
  static const std::string uniform_doc = doc_of<UniformArmParams<double>>();
  py::class_<PyModel>(m, "Model", model_doc.c_str())
      .def(py::init([](const py::args& args, const py::kwargs& kw) {
        return model_from(keywords_of<ArmParams<double>>(args, kw));
      }))
      .def_static("uniform", [](const py::args& args, const py::kwargs& kw) {
        return uniform_from(keywords_of<UniformArmParams<double>>(args, kw));
      }, uniform_doc.c_str())
      .def_property_readonly("n", [](const PyModel& p) { return p.model.n(); }, "number of joints")
      .def_property_readonly("L", [](const PyModel& p) { return Eigen::VectorXd(p.model.L()); }, "link lengths [m] (n,)")
      .def_property_readonly("Lc", [](const PyModel& p) { return Eigen::VectorXd(p.model.Lc()); },
                             "centre-of-mass distances [m] (n,)")
      .def_property_readonly("m", [](const PyModel& p) { return Eigen::VectorXd(p.model.m()); }, "link masses [kg] (n,)")
      .def_property_readonly("I", [](const PyModel& p) { return Eigen::VectorXd(p.model.I()); },
                             "moments of inertia about the centres of mass [kg m^2] (n,)")
      .def_property_readonly("B", [](const PyModel& p) { return Eigen::MatrixXd(p.model.B()); },
                             "viscous friction matrix [N m s/rad] (n, n)")
      .def_property_readonly("m_load", [](const PyModel& p) { return p.model.m_load(); }, "tip load [kg]")
      .def_property_readonly("g0", [](const PyModel& p) { return p.model.g0(); }, "gravity along -y [m/s^2]")
      .def("__repr__", [](const PyModel& p) { return repr(p.model); })
      .def("params", [](const PyModel& p) { return params_to_python(p.model.params(), py::dict()); },
           "the link-by-link parameters as a dict of plain values (Model(**params) rebuilds the arm)")
      .def("__reduce__", [](const PyModel& p) {  // pickles at every protocol: process pools, cluster workers
        return py::make_tuple(py::object(py::module_::import("nrplanar._nrplanar").attr("_build")),
                              py::make_tuple("arm", "links", py::none(), params_to_python(p.model.params(), py::dict())));
      });

  m.def(
      "kinmodel",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}}, n);
        Output x(s.batch(), {2}), J(s.batch(), {2, n}), Jd(s.batch(), {2, n});
        for_each_state(p, s, [&](Data<double>& d, long i) {
          kinmodel(p.model, d, s(0, i), s(1, i));
          x.set(i, d.x);
          J.set(i, d.J);
          Jd.set(i, d.Jd);
        });
        return py::make_tuple(x.array(), J.array(), Jd.array());
      },
      R"doc(Direct kinematics of the paper's eqs. (2)-(6): returns (x, J, Jd).

x (2,) tip position [m]; J (2, n) Jacobian [m/rad]; Jd (2, n) its time derivative [m/(rad s)].
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
Batch: q and/or qd of shape (k, n) give x (k, 2), J (k, 2, n), Jd (k, 2, n), computed in C++ without the GIL.)doc",
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "dynmodel",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}}, n);
        Output x(s.batch(), {2}), J(s.batch(), {2, n}), Jd(s.batch(), {2, n}), H(s.batch(), {n, n}),
            h(s.batch(), {n}), g(s.batch(), {n});
        for_each_state(p, s, [&](Data<double>& d, long i) {
          dynmodel(p.model, d, s(0, i), s(1, i));
          x.set(i, d.x);
          J.set(i, d.J);
          Jd.set(i, d.Jd);
          H.set(i, d.H);
          h.set(i, d.h.transpose());
          g.set(i, d.g.transpose());
        });
        return py::make_tuple(x.array(), J.array(), Jd.array(), H.array(), h.array(), g.array());
      },
      R"doc(The complete model of the paper's eqs. (2)-(15): returns (x, J, Jd, H, h, g) of
tau = H qdd + h + B qd + g (eq. 7).

H (n, n) inertia [kg m^2]; h (n,) Coriolis and centrifugal torques [N m]; g (n,) gravity torques [N m].
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
Batch: q and/or qd of shape (k, n) give every output with a leading axis of k, computed in C++ without the GIL.)doc",
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "joint_positions",
      [](PyModel& p, const ArrayArg& q) {
        const long n = p.model.n();
        const States s({{&q, "q"}}, n);
        Output P(s.batch(), {2, n + 1});
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
        for_each_state(p, s, [&](Data<double>& d, long i) {
          kinmodel(p.model, d, s(0, i), zero);
          P.set(i, d.joints);
        });
        return P.array();
      },
      R"doc(Base, joints 2..n and tip in the base frame [m]: shape (2, n+1), or (k, 2, n+1) for q of shape (k, n).)doc",
      py::arg("model"), py::arg("q"));
}

}  // namespace nrplanar::python
