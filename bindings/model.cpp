// nrplanar.Model and the paper's two M-files, kinmodel and dynmodel.
#include "bindings.hpp"

#include <iomanip>
#include <sstream>

namespace nrplanar::python {

namespace {

/// B given as None (no friction), a number (b I), a vector (diagonal) or an n x n matrix.
Eigen::MatrixXd friction_arg(const py::object& B, long n) {
  if (B.is_none()) return Eigen::MatrixXd::Zero(n, n);
  const Array a = py::cast<Array>(B);
  check_finite(a, "B");
  if (a.ndim() == 0) return a.data()[0] * Eigen::MatrixXd::Identity(n, n);
  if (a.ndim() == 1 && a.shape(0) == n) return Eigen::Map<const Eigen::VectorXd>(a.data(), n).asDiagonal();
  if (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == n)
    return Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(a.data(), n, n);
  throw py::value_error("B: expected a number, shape (" + std::to_string(n) + ",) or (" + std::to_string(n) + ", " +
                        std::to_string(n) + "), got " + shape_of(a));
}

Eigen::VectorXd parameter_arg(const Array& a, const char* name) {
  if (a.ndim() != 1 || a.shape(0) < 1)
    throw py::value_error(std::string(name) + ": expected a non-empty vector, got shape " + shape_of(a));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));  // finiteness is checked by Model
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
  py::class_<PyModel>(m, "Model", R"doc(Parameters of an n-R planar arm moving in the vertical x-y plane (gravity along -y).

Parameters
----------
L : array (n,)      link lengths [m], > 0
Lc : array (n,)     distance from joint i to the centre of mass of link i [m]
m : array (n,)      link masses [kg], >= 0
I : array (n,)      moments of inertia about the centres of mass [kg m^2], >= 0
B : None, float, array (n,) or (n, n)
                    viscous friction [N m s/rad], symmetric positive semidefinite (None: no friction)
m_load : float      point mass at the tip [kg], >= 0
g0 : float          gravity along -y [m/s^2]; 0 gives a horizontal plane

Invalid values raise ValueError naming the parameter and the index.)doc")
      .def(py::init([](const Array& L, const Array& Lc, const Array& mass, const Array& I, const py::object& B,
                       double m_load, double g0) {
             const Eigen::VectorXd l = parameter_arg(L, "L");
             return PyModel(Modeld(l, parameter_arg(Lc, "Lc"), parameter_arg(mass, "m"), parameter_arg(I, "I"),
                                   friction_arg(B, l.size()), m_load, g0));
           }),
           py::arg("L"), py::arg("Lc"), py::arg("m"), py::arg("I"), py::arg("B") = py::none(),
           py::arg("m_load") = 0.0, py::arg("g0") = 9.81)
      .def_static(
          "uniform",
          [](int n, double length, double mass, double friction, double m_load, double g0) {
            return PyModel(Modeld::uniform(n, length, mass, friction, m_load, g0));
          },
          R"doc(n identical slender rods: length [m], mass [kg], centre of mass at mid-length, I = mass length^2 / 12,
friction b [N m s/rad] at every joint (B = b I).)doc",
          py::arg("n"), py::arg("length") = 1.0, py::arg("mass") = 1.0, py::arg("friction") = 0.0,
          py::arg("m_load") = 0.0, py::arg("g0") = 9.81)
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
      .def(py::pickle(  // so that models travel to process pools and cluster workers
          [](const PyModel& p) {
            const Modeld& d = p.model;
            return py::make_tuple(Eigen::VectorXd(d.L()), Eigen::VectorXd(d.Lc()), Eigen::VectorXd(d.m()),
                                  Eigen::VectorXd(d.I()), Eigen::MatrixXd(d.B()), d.m_load(), d.g0());
          },
          [](const py::tuple& t) {
            if (t.size() != 7) throw py::value_error("Model: invalid pickled state");
            return PyModel(Modeld(t[0].cast<Eigen::VectorXd>(), t[1].cast<Eigen::VectorXd>(),
                                  t[2].cast<Eigen::VectorXd>(), t[3].cast<Eigen::VectorXd>(),
                                  t[4].cast<Eigen::MatrixXd>(), t[5].cast<double>(), t[6].cast<double>()));
          }));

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
