// Built against the installed package, as a user would: dynamic-size Model<double>, the model's algorithms and
// sim::simulate (the paper's example 1 for 2 s). CTest builds it twice, with the default flags and with
// -O3 -march=native, and the second run compares its numbers with the first's:
//
//   consumer OUT            writes the numbers (%.17g, one per line, each with its name) to OUT
//   consumer OUT --compare REF    also compares them with REF, else exit 1
//
// The model's quantities (straight-line arithmetic) must agree to 1e-12 max(1, |a|): FMA and vector code change
// roundings only. The simulated states to 1e-8 (the solver's rtol): CVODES chooses its steps from error estimates
// made of those roundings, so the two builds take different steps (a different number of right-hand sides, which
// is printed, not compared) and agree to the accuracy the integration has, not to the last bit.
//
// A 2-R arm stretched along x must also have its tip at (L1 + L2, 0) exactly.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

namespace {

using Eigen::VectorXd;
struct Number {
  std::string name;
  double value, tolerance;  // relative to max(1, |value|)
};
using Numbers = std::vector<Number>;

void add(Numbers& out, const std::string& name, const Eigen::MatrixXd& m, double tolerance = 1e-12) {
  for (long i = 0; i < m.size(); ++i) out.push_back({name + "[" + std::to_string(i) + "]", m.data()[i], tolerance});
}

/// The model's quantities at one state of the 5-R arm of example 1, and 2 s of its closed loop.
Numbers compute() {
  Numbers out;
  const auto model = nrplanar::Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  nrplanar::Data<double> data(model);
  const VectorXd q0 = (VectorXd(5) << 1.4, -0.5, -0.6, -0.5, -0.4).finished();
  const VectorXd qd = (VectorXd(5) << 0.3, -0.2, 0.1, 0.4, -0.5).finished();
  const VectorXd tau = (VectorXd(5) << 1.0, -2.0, 0.5, 0.25, -0.1).finished();
  nrplanar::dynmodel(model, data, q0, qd);
  add(out, "x", data.x);
  add(out, "J", data.J);
  add(out, "H", data.H);
  add(out, "h", data.h);
  add(out, "g", data.g);
  add(out, "aba", nrplanar::aba(model, data, q0, qd, tau));

  nrplanar::LineParams<double> line;
  line.x0 = nrplanar::fast_kinematics(model, data, q0, VectorXd::Zero(5)).x;
  line.x1 = Eigen::Vector2d(0.75, 0.55);
  line.T = 1.5;
  line.t0 = 0.25;
  const nrplanar::LineTask<double> task(line);
  nrplanar::PseudoinverseParams<double> gains;
  gains.Kp = 400.0;
  gains.Kv = 40.0;
  gains.null_damping = 2.0;
  nrplanar::PseudoinverseControl<double> control(model, gains);
  nrplanar::sim::Options o;
  o.t_end = 2.0;
  o.dt = 0.5;
  const auto r = nrplanar::sim::simulate(
      model, [&](double t, const VectorXd& q, const VectorXd& v, const nrplanar::sim::Reference& ref,
                 VectorXd& u) { control.compute(t, q, v, ref, u); },
      [&](double t, nrplanar::sim::Reference& ref) { task(t, ref); }, q0, VectorXd::Zero(5), o);
  add(out, "sim.q", r.q, o.rtol);
  add(out, "sim.error", r.error, o.rtol);
  std::printf("consumer: %ld right-hand sides\n", r.stats.rhs_evals);
  return out;
}

bool tip_of_stretched_2r() {
  const auto model = nrplanar::Model<double, 2>::uniform(2, 0.5);
  nrplanar::Data<double, 2> data(model);
  nrplanar::kinmodel(model, data, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  return data.x(0) == 1.0 && data.x(1) == 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && !(argc == 4 && std::string(argv[2]) == "--compare")) {
    std::fprintf(stderr, "usage: consumer OUT [--compare REF]\n");
    return 2;
  }
  std::printf("consumer: nrplanar::%s, EIGEN_MAX_STATIC_ALIGN_BYTES %d\n", nrplanar::abi_tag,
              EIGEN_MAX_STATIC_ALIGN_BYTES);
  if (!tip_of_stretched_2r()) {
    std::printf("consumer: the stretched 2-R arm's tip is not at (1, 0)\n");
    return 1;
  }
  const Numbers mine = compute();
  std::ofstream(argv[1]) << [&] {
    std::string s;
    char buf[64];
    for (const auto& m : mine) {
      std::snprintf(buf, sizeof buf, " %.17g\n", m.value);
      s += m.name + buf;
    }
    return s;
  }();
  if (argc == 2) return 0;
  std::ifstream ref(argv[3]);
  std::string name;
  double v;
  std::size_t k = 0, equal = 0, bad = 0;
  double worst = 0;
  for (; ref >> name >> v; ++k) {
    if (k >= mine.size() || mine[k].name != name) {
      std::printf("consumer: %s has %s where this build has %s\n", argv[3], name.c_str(),
                  k < mine.size() ? mine[k].name.c_str() : "nothing");
      return 1;
    }
    const double a = mine[k].value, d = std::abs(a - v) / std::max(1.0, std::abs(a));
    equal += a == v;
    worst = std::max(worst, d / mine[k].tolerance);
    if (!(d <= mine[k].tolerance)) {
      std::printf("consumer: %s = %.17g here, %.17g in %s\n", name.c_str(), a, v, argv[3]);
      ++bad;
    }
  }
  if (k != mine.size()) {
    std::printf("consumer: %s has %zu numbers, this build %zu\n", argv[3], k, mine.size());
    return 1;
  }
  std::printf("consumer: %zu numbers against %s: %zu bit for bit, the largest difference %.3g of its bound\n", k,
              argv[3], equal, worst);
  return bad == 0 ? 0 : 1;
}
