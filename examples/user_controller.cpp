// A controller written by the user: joint-space PD with gravity compensation, tau = Kp (q_d - q) - Kd qd + g(q),
// holding the arm of example 1 at a set point. Any callable with the ControllerFunction signature will do.
//
// Check by energy: with e = q_d - q, V = 1/2 qd^T H(q) qd + 1/2 Kp |e|^2 is a Lyapunov function,
// dV/dt = -qd^T (Kd + B) qd <= 0 (the gravity term cancels, qd^T (Hd/2 - C) qd = 0), so V must not increase
// between output samples (beyond the integration error, 1e-7 of V(0)) and q must reach q_d (to 1e-6 rad at 10 s:
// the slowest mode, the base joint's, decays as exp(-Kd t / (2 H_11)) ~ exp(-2 t)). The light distal links make
// the loop stiff (poles near -Kd / H_55), so the run uses BDF.
#include <algorithm>
#include <cstdio>

#include <nrplanar/energy.hpp>
#include <nrplanar/rnea.hpp>

#include "example1.hpp"

namespace {

/// The user's controller: gains [N m/rad], [N m s/rad], the set point [rad], and its own workspace.
class PdGravity {
 public:
  PdGravity(const nrplanar::Modeld& model, double kp, double kd, Eigen::VectorXd q_d)
      : model_(model), data_(model_), kp_(kp), kd_(kd), q_d_(std::move(q_d)), zero_(Eigen::VectorXd::Zero(model.n())) {}

  void operator()(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const nrplanar::sim::Reference&,
                  Eigen::VectorXd& tau) {
    tau = nrplanar::rnea(model_, data_, q, zero_, zero_);  // g(q): the torque that holds q at rest
    tau += kp_ * (q_d_ - q) - kd_ * qd;
  }

 private:
  nrplanar::Modeld model_;
  nrplanar::Data<double> data_;
  double kp_, kd_;
  Eigen::VectorXd q_d_, zero_;
};

}  // namespace

int main() {
  const example1::Setup s;
  const Eigen::VectorXd q_d = (Eigen::VectorXd(5) << 0.8, 0.3, -0.4, 0.6, -0.2).finished();
  const double kp = 400.0, kd = 80.0;  // [N m/rad], [N m s/rad]
  nrplanar::sim::Options o;
  o.t_end = 10.0;
  o.method = nrplanar::sim::Method::bdf;
  o.dt = 0.01;
  // no task: the controller holds a joint set point; the result's references and errors are NaN
  const auto r = nrplanar::sim::simulate(s.model, PdGravity(s.model, kp, kd, q_d), {}, s.q0, s.qd0, o);

  nrplanar::Data<double> data(s.model);
  auto V = [&](long k) {
    const Eigen::VectorXd q = r.q.row(k).transpose(), qd = r.qd.row(k).transpose();
    return nrplanar::kinetic_energy(s.model, data, q, qd) + 0.5 * kp * (q_d - q).squaredNorm();
  };
  double worst_rise = 0;
  for (long k = 1; k < r.size(); ++k) worst_rise = std::max(worst_rise, V(k) - V(k - 1));
  const long last = r.size() - 1;
  std::printf("user_controller: PD + gravity compensation to a set point, %g s, %ld right-hand sides, V(0) = %.4g J\n",
              r.t(last), r.stats.rhs_evals, V(0));
  bool ok = example1::check("largest rise of V between samples / V(0)", worst_rise / V(0), 1e-7);
  ok &= example1::check("final |q - q_d| [rad]", (r.q.row(last).transpose() - q_d).norm(), 1e-6);
  return ok ? 0 : 1;
}
