// The recursive algorithms: inverse and forward dynamics, inertia and Coriolis matrices, fast kinematics,
// energies and centre of mass, and the derivatives of the dynamics.
#include "bindings.hpp"

namespace nrplanar::python {

namespace {

/// One float64 output of shape `shape` per state (a leading axis of k for a batch); compute(data, i) gives row i.
template <typename F>
py::array_t<double> per_state(PyModel& p, const States& s, std::initializer_list<py::ssize_t> shape, F&& compute) {
  Output out(s.batch(), shape);
  for_each_state(p, s, [&](Data<double>& d, long i) { out.set(i, compute(d, i)); });
  return out.array();
}

/// A scalar per state: a Python float for a single call, an array (k,) for a batch.
template <typename F>
py::object scalar_per_state(PyModel& p, const States& s, F&& compute) {
  if (s.batch() < 0) return py::float_(compute(p.data(), 0L));
  return per_state(p, s, {}, std::forward<F>(compute));
}

constexpr const char* batch_note =
    "\nBatch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.";

std::string doc(const std::string& text) { return text + batch_note; }

}  // namespace

void bind_algorithms(py::module_& m) {
  m.def(
      "rnea",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd, const ArrayArg& qdd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&qdd, "qdd"}}, n);
        return per_state(p, s, {n}, [&](Data<double>& d, long i) -> const Eigen::VectorXd& {
          return rnea(p.model, d, s(0, i), s(1, i), s(2, i));
        });
      },
      doc(R"doc(Inverse dynamics tau = H qdd + h + B qd + g (paper eq. 7) by the recursive Newton-Euler algorithm, O(n).

q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].
Returns tau (n,) joint torques [N m], tip load, friction and gravity included.)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("qdd"));

  m.def(
      "nonlinear_effects",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}}, n);
        return per_state(p, s, {n}, [&](Data<double>& d, long i) -> const Eigen::VectorXd& {
          return nonlinear_effects(p.model, d, s(0, i), s(1, i));
        });
      },
      doc(R"doc(h + B qd + g [N m] (n,): the torques of rnea at qdd = 0, O(n).

q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "gravity",
      [](PyModel& p, const ArrayArg& q) {
        const long n = p.model.n();
        const States s({{&q, "q"}}, n);
        return per_state(p, s, {n}, [&](Data<double>& d, long i) -> const Eigen::VectorXd& {
          return gravity(p.model, d, s(0, i));
        });
      },
      doc(R"doc(Gravity torques g = dV/dq [N m] (n,), O(n). q (n,) joint angles [rad].)doc").c_str(),
      py::arg("model"), py::arg("q"));

  m.def(
      "crba",
      [](PyModel& p, const ArrayArg& q) {
        const long n = p.model.n();
        const States s({{&q, "q"}}, n);
        return per_state(p, s, {n, n}, [&](Data<double>& d, long i) -> const Eigen::MatrixXd& {
          return crba(p.model, d, s(0, i));
        });
      },
      doc(R"doc(Joint-space inertia matrix H [kg m^2] (n, n), symmetric, by the composite-rigid-body algorithm, O(n^2).

q (n,) joint angles [rad].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"));

  m.def(
      "aba",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd, const ArrayArg& tau) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&tau, "tau"}}, n);
        return per_state(p, s, {n}, [&](Data<double>& d, long i) -> const Eigen::VectorXd& {
          return aba(p.model, d, s(0, i), s(1, i), s(2, i));
        });
      },
      doc(R"doc(Forward dynamics qdd = H^-1 (tau - h - B qd - g) [rad/s^2] (n,) by the articulated-body algorithm, O(n).

q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("tau"));

  m.def(
      "forward_dynamics",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd, const ArrayArg& tau) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&tau, "tau"}}, n);
        return per_state(p, s, {n}, [&](Data<double>& d, long i) -> const Eigen::VectorXd& {
          return forward_dynamics(p.model, d, s(0, i), s(1, i), s(2, i));
        });
      },
      doc(R"doc(Forward dynamics qdd [rad/s^2] (n,) like aba, by a Cholesky factorisation of H (O(n^3)).

q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].
Raises ValueError when H is not positive definite.)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("tau"));

  m.def(
      "coriolis_matrix",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}}, n);
        return per_state(p, s, {n, n}, [&](Data<double>& d, long i) -> const Eigen::MatrixXd& {
          return coriolis_matrix(p.model, d, s(0, i), s(1, i));
        });
      },
      doc(R"doc(Coriolis matrix C [kg m^2/s] (n, n) with C qd = h and Hdot - 2C skew-symmetric (Hdot = C + C^T), O(n^2).

q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "kinematics",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}}, n);
        Output x(s.batch(), {2}), J(s.batch(), {2, n}), Jd(s.batch(), {2, n}), Jdqd(s.batch(), {2}),
            joints(s.batch(), {2, n + 1}), com(s.batch(), {2, n});
        for_each_state(p, s, [&](Data<double>& d, long i) {
          fast_kinematics(p.model, d, s(0, i), s(1, i));
          x.set(i, d.x);
          J.set(i, d.J);
          Jd.set(i, d.Jd);
          Jdqd.set(i, d.Jdqd);
          joints.set(i, d.joints);
          com.set(i, d.com);
        });
        return py::make_tuple(x.array(), J.array(), Jd.array(), Jdqd.array(), joints.array(), com.array());
      },
      doc(R"doc(Direct kinematics in O(n): returns (x, J, Jd, Jdqd, joints, com).

x (2,) tip position [m]; J (2, n) Jacobian [m/rad]; Jd (2, n) its time derivative [m/(rad s)];
Jdqd (2,) = Jd qd, the tip acceleration at qdd = 0 [m/s^2]; joints (2, n+1) base, joints 2..n and tip [m];
com (2, n) centres of mass of the links [m]. The same x, J, Jd as kinmodel.
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "kinetic_energy",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const States s({{&q, "q"}, {&qd, "qd"}}, p.model.n());
        return scalar_per_state(p, s, [&](Data<double>& d, long i) -> const double& {
          return kinetic_energy(p.model, d, s(0, i), s(1, i));
        });
      },
      doc(R"doc(Kinetic energy 1/2 qd^T H qd [J] (float), O(n). q (n,) [rad]; qd (n,) [rad/s].)doc").c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "potential_energy",
      [](PyModel& p, const ArrayArg& q) {
        const States s({{&q, "q"}}, p.model.n());
        return scalar_per_state(p, s, [&](Data<double>& d, long i) -> const double& {
          return potential_energy(p.model, d, s(0, i));
        });
      },
      doc(R"doc(Potential energy g0 (sum m_i y_ci + m_load y_tip) [J] (float), zero at the base height. q (n,) [rad].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"));

  m.def(
      "energy",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd) {
        const States s({{&q, "q"}, {&qd, "qd"}}, p.model.n());
        return scalar_per_state(p, s, [&](Data<double>& d, long i) -> const double& {
          return energy(p.model, d, s(0, i), s(1, i));
        });
      },
      doc(R"doc(Total mechanical energy kinetic + potential [J] (float). q (n,) [rad]; qd (n,) [rad/s].)doc").c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"));

  m.def(
      "center_of_mass",
      [](PyModel& p, const ArrayArg& q) {
        const States s({{&q, "q"}}, p.model.n());
        return per_state(p, s, {2}, [&](Data<double>& d, long i) -> const Eigen::Vector2d& {
          return center_of_mass(p.model, d, s(0, i));
        });
      },
      doc(R"doc(Centre of mass of all links and the tip load [m] (2,). q (n,) joint angles [rad].
Raises ValueError for a massless arm.)doc")
          .c_str(),
      py::arg("model"), py::arg("q"));

  m.def(
      "jacobian_com",
      [](PyModel& p, const ArrayArg& q) {
        const long n = p.model.n();
        const States s({{&q, "q"}}, n);
        return per_state(p, s, {2, n}, [&](Data<double>& d, long i) -> const Eigen::Matrix2Xd& {
          return jacobian_com(p.model, d, s(0, i));
        });
      },
      doc(R"doc(Jacobian of the centre of mass d com / dq [m/rad] (2, n); g = g0 M Jcom[1] with the total mass M.
q (n,) joint angles [rad]. Raises ValueError for a massless arm.)doc")
          .c_str(),
      py::arg("model"), py::arg("q"));

  m.def(
      "rnea_derivatives",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd, const ArrayArg& qdd) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&qdd, "qdd"}}, n);
        Output dq(s.batch(), {n, n}), dqd(s.batch(), {n, n});
        for_each_state(p, s, [&](Data<double>& d, long i) {
          dq.set(i, rnea_derivatives(p.model, d, s(0, i), s(1, i), s(2, i)));
          dqd.set(i, d.dtau_dqd);
        });
        return py::make_tuple(dq.array(), dqd.array());
      },
      doc(R"doc(Derivatives of rnea, analytic and O(n^2): returns (dtau_dq, dtau_dqd).

dtau_dq (n, n) [N m/rad]; dtau_dqd (n, n) [N m s/rad]; entry [i, j] is d tau_i / d q_j. d tau / d qdd = crba.
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("qdd"));

  m.def(
      "aba_derivatives",
      [](PyModel& p, const ArrayArg& q, const ArrayArg& qd, const ArrayArg& tau) {
        const long n = p.model.n();
        const States s({{&q, "q"}, {&qd, "qd"}, {&tau, "tau"}}, n);
        Output dq(s.batch(), {n, n}), dqd(s.batch(), {n, n}), dtau(s.batch(), {n, n});
        for_each_state(p, s, [&](Data<double>& d, long i) {
          dq.set(i, aba_derivatives(p.model, d, s(0, i), s(1, i), s(2, i)));
          dqd.set(i, d.dqdd_dqd);
          dtau.set(i, d.Minv);
        });
        return py::make_tuple(dq.array(), dqd.array(), dtau.array());
      },
      doc(R"doc(Derivatives of the forward dynamics qdd = aba(q, qd, tau): returns (dqdd_dq, dqdd_dqd, dqdd_dtau).

dqdd_dq (n, n) [1/s^2]; dqdd_dqd (n, n) [1/s]; dqdd_dtau = H^-1 (n, n) [1/(kg m^2)]; entry [i, j] is
d qdd_i / d x_j. From the rnea derivatives: d qdd = -H^-1 d tau. Raises ValueError when H is not positive definite.
q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].)doc")
          .c_str(),
      py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("tau"));
}

}  // namespace nrplanar::python
