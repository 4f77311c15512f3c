// A 1 kHz digital control loop with a compile-time number of joints: the paper's control (16) on a 5-R arm
// tracking a straight line, the way it would run on a robot's controller. Everything is built before the loop;
// inside it nothing allocates (Model<double, 5>: fixed-size Eigen types, and the controller owns its workspace).
// The "robot" here is the model itself, integrated between ticks by RK4 on nrplanar::aba with the torque held.
//
//   controller_loop [seconds]      prints the tracking error and the time per controller call
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/aba.hpp>
#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/task/line.hpp>

namespace {

constexpr int N = 5;
using Model5 = nrplanar::Model<double, N>;
using Vector = Eigen::Matrix<double, N, 1>;

/// One RK4 step of the arm over h with the torque held (the zero-order hold of the digital controller).
void step(const Model5& model, nrplanar::Data<double, N>& data, Vector& q, Vector& qd, const Vector& tau, double h) {
  auto acc = [&](const Vector& qq, const Vector& vv) -> Vector { return nrplanar::aba(model, data, qq, vv, tau); };
  const Vector k1q = qd, k1v = acc(q, qd);
  const Vector k2q = qd + h / 2 * k1v, k2v = acc(q + h / 2 * k1q, k2q);
  const Vector k3q = qd + h / 2 * k2v, k3v = acc(q + h / 2 * k2q, k3q);
  const Vector k4q = qd + h * k3v, k4v = acc(q + h * k3q, k4q);
  q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

}  // namespace

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::atof(argv[1]) : 3.0;
  if (!(t_end > 0)) {
    std::fprintf(stderr, "controller_loop: the duration must be > 0 s, got '%s'\n", argv[1]);
    return 2;
  }
  const Model5 model = Model5::uniform(N, 0.4, 2.0, 0.1, 0.5);
  nrplanar::Data<double, N> plant(model), kin(model);
  Vector q, qd = Vector::Zero();
  q << 1.4, -0.5, -0.6, -0.5, -0.4;
  nrplanar::kinmodel(model, kin, q, qd);
  const Eigen::Vector2d start = kin.x, goal = start + Eigen::Vector2d(-0.7, -0.5);
  nrplanar::LineParams<double> segment;  // the catalog's parameters: the same names as in Python and run files
  segment.x0 = start;
  segment.x1 = goal;
  segment.T = 2.0;
  segment.t0 = 0.25;
  const nrplanar::LineTask<double> line(segment);
  nrplanar::PseudoinverseParams<double, N> gains;
  gains.Kp = 400.0;
  gains.Kv = 40.0;
  gains.null_damping = 2.0;  // damps the self-motion
  nrplanar::PseudoinverseControl<double, N> control(model, gains);

  const double period = 1e-3;  // 1 kHz
  const long ticks = static_cast<long>(t_end / period + 0.5);
  nrplanar::TaskReference<double> ref;
  Vector tau;
  double worst_error = 0, total_us = 0, worst_us = 0;
  for (long k = 0; k < ticks; ++k) {
    const double t = k * period;
    const auto t0 = std::chrono::steady_clock::now();
    line(t, ref);
    control.compute(t, q, qd, ref, tau);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    total_us += us;
    worst_us = std::max(worst_us, us);
    worst_error = std::max(worst_error, (ref.x - control.data().x).norm());
    for (int sub = 0; sub < 4; ++sub) step(model, plant, q, qd, tau, period / 4);
  }
  nrplanar::kinmodel(model, kin, q, qd);
  std::printf("controller_loop: %ld ticks at 1 kHz, N = %d\n", ticks, N);
  std::printf("  task error: max %.3g m at the ticks (zero-order hold), final %.3g m\n", worst_error,
              (goal - kin.x).norm());
  std::printf("  controller call (task + control (16)): mean %.2f us, max %.2f us\n", total_us / ticks, worst_us);
  return 0;
}
