// Pinocchio on the bench's planar chain: revolute joints about z (JointModelRZ) placed along x, gravity along -y.
// Header-only use of Pinocchio, compiled with the same flags as nrplanar.
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/compute-all-terms.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <memory>

#include "compare.hpp"

namespace bench {
namespace {

pinocchio::Model build(const Chain& c) {
  pinocchio::Model model;
  pinocchio::JointIndex parent = 0;
  for (int i = 0; i < c.n; ++i) {
    pinocchio::SE3 placement = pinocchio::SE3::Identity();
    placement.translation() << (i == 0 ? 0.0 : c.L[i - 1]), 0.0, 0.0;
    parent = model.addJoint(parent, pinocchio::JointModelRZ(), placement, "joint" + std::to_string(i + 1));
    const Eigen::Matrix3d I = c.I[i] * Eigen::Matrix3d::Identity();
    model.appendBodyToJoint(parent, pinocchio::Inertia(c.m[i], Eigen::Vector3d(c.lc[i], 0, 0), I),
                            pinocchio::SE3::Identity());
  }
  model.gravity.linear() << 0.0, -c.g0, 0.0;
  return model;
}

struct Fixture {
  pinocchio::Model model;
  pinocchio::Data data;
  Eigen::MatrixXd q, qd, qdd, tau;
  Fixture(const Chain& c, const States& s)
      : model(build(c)), data(model), q(c.n, States::K), qd(c.n, States::K), qdd(c.n, States::K), tau(c.n, States::K) {
    for (int k = 0; k < States::K; ++k)
      for (int i = 0; i < c.n; ++i) {
        q(i, k) = s.q_at(k)[i];
        qd(i, k) = s.qd_at(k)[i];
        qdd(i, k) = s.qdd_at(k)[i];
        tau(i, k) = s.tau_at(k)[i];
      }
  }
};

std::vector<double> vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
std::vector<double> mat(const Eigen::MatrixXd& M) {
  std::vector<double> out;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) out.push_back(M(i, j));
  return out;
}

// One call per operation, out of line as in Pinocchio's own benchmark/timings.cpp.
NRPLANAR_BENCH_NOINLINE void run_rnea(Fixture& f, int k) {
  pinocchio::rnea(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_crba(Fixture& f, int k) { pinocchio::crba(f.model, f.data, f.q.col(k)); }
NRPLANAR_BENCH_NOINLINE void run_aba(Fixture& f, int k) {
  pinocchio::aba(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_nle(Fixture& f, int k) {
  pinocchio::nonLinearEffects(f.model, f.data, f.q.col(k), f.qd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_all(Fixture& f, int k) {
  pinocchio::computeAllTerms(f.model, f.data, f.q.col(k), f.qd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_rnea_derivatives(Fixture& f, int k) {
  pinocchio::computeRNEADerivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_aba_derivatives(Fixture& f, int k) {
  pinocchio::computeABADerivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k));
}

template <void (*Fn)(Fixture&, int)>
void reg(const char* op, const std::shared_ptr<Fixture>& f) {
  benchmark::RegisterBenchmark(("pinocchio/" + std::string(op) + "/" + std::to_string(f->model.nv)).c_str(),
                               [f](benchmark::State& st) {
                                 int k = 0;
                                 for (auto _ : st) {
                                   Fn(*f, k);
                                   benchmark::ClobberMemory();
                                   k = (k + 1) % States::K;
                                 }
                               })
      ->Unit(benchmark::kNanosecond);
}

}  // namespace

Backend pinocchio_backend() {
  Backend b;
  b.name = "pinocchio";
  b.version = PINOCCHIO_VERSION;
  b.all_terms = "computeAllTerms (M, nle, g, joint Jacobians, CoM, its Jacobian, energies)";
  b.values = [](const Chain& c, const States& s, int k) {
    Fixture f(c, s);
    Values v;
    v.tau = vec(pinocchio::rnea(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k)));
    pinocchio::crba(f.model, f.data, f.q.col(k));
    f.data.M.triangularView<Eigen::StrictlyLower>() = f.data.M.transpose().triangularView<Eigen::StrictlyLower>();
    for (int i = 0; i < c.n; ++i)
      for (int j = 0; j < c.n; ++j) v.M.push_back(f.data.M(i, j));
    v.qdd = vec(pinocchio::aba(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k)));
    v.nle = vec(pinocchio::nonLinearEffects(f.model, f.data, f.q.col(k), f.qd.col(k)));
    v.g = vec(pinocchio::computeGeneralizedGravity(f.model, f.data, f.q.col(k)));
    run_rnea_derivatives(f, k);
    v.dtau_dq = mat(f.data.dtau_dq);
    v.dtau_dqd = mat(f.data.dtau_dv);
    run_aba_derivatives(f, k);
    v.dqdd_dq = mat(f.data.ddq_dq);
    v.dqdd_dqd = mat(f.data.ddq_dv);
    return v;
  };
  b.register_benchmarks = [](const Chain& c, const States& s) {
    auto f = std::make_shared<Fixture>(c, s);
    reg<run_rnea>("rnea", f);
    reg<run_crba>("crba", f);
    reg<run_aba>("aba", f);
    reg<run_nle>("nle", f);
    reg<run_all>("all", f);
    reg<run_rnea_derivatives>("rnea_derivatives", f);
    reg<run_aba_derivatives>("aba_derivatives", f);
  };
  return b;
}

}  // namespace bench
