// MuJoCo on the bench's planar chain: nested bodies along x, hinge joints about z, gravity along -y (so the arm
// moves in the x-y plane, as nrplanar's), explicit inertials, no geoms, contacts and constraints disabled.
// The operations are the pieces of MuJoCo's own forward pipeline (mj_fwdPosition / mj_fwdVelocity /
// mj_fwdAcceleration) that compute the same quantities.
#include <mujoco/mujoco.h>

#include <memory>
#include <sstream>
#include <stdexcept>

#include "compare.hpp"

namespace bench {
namespace {

std::string mjcf(const Chain& c) {
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"planar" << c.n << "\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option gravity=\"0 " << -c.g0 << " 0\" integrator=\"Euler\">\n"
    << "    <flag contact=\"disable\" constraint=\"disable\"/>\n"
    << "  </option>\n  <worldbody>\n";
  for (int i = 0; i < c.n; ++i) {
    x << std::string(4 + 2 * i, ' ') << "<body name=\"link" << i + 1 << "\" pos=\"" << (i == 0 ? 0.0 : c.L[i - 1])
      << " 0 0\">\n"
      << std::string(6 + 2 * i, ' ') << "<joint name=\"joint" << i + 1
      << "\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\" damping=\"0\" armature=\"0\"/>\n"
      << std::string(6 + 2 * i, ' ') << "<inertial pos=\"" << c.lc[i] << " 0 0\" mass=\"" << c.m[i]
      << "\" diaginertia=\"" << c.I[i] << " " << c.I[i] << " " << c.I[i] << "\"/>\n";
  }
  for (int i = c.n - 1; i >= 0; --i) x << std::string(4 + 2 * i, ' ') << "</body>\n";
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

struct Fixture {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int n = 0;
  std::vector<double> q, qd, qdd, tau, out, rhs;
  Fixture(const Chain& c, const States& s) : n(c.n), q(s.q), qd(s.qd), qdd(s.qdd), tau(s.tau), out(c.n), rhs(c.n) {
    char err[1000] = "";
    mjSpec* spec = mj_parseXMLString(mjcf(c).c_str(), nullptr, err, sizeof err);
    if (!spec) throw std::runtime_error(std::string("MuJoCo: ") + err);
    m = mj_compile(spec, nullptr);
    mj_deleteSpec(spec);
    if (!m) throw std::runtime_error("MuJoCo: mj_compile failed");
    if (m->nv != n) throw std::runtime_error("MuJoCo: wrong number of dofs");
    d = mj_makeData(m);
  }
  ~Fixture() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Fixture(const Fixture&) = delete;
  Fixture& operator=(const Fixture&) = delete;
  void set(int k, bool with_qd = true) {
    mju_copy(d->qpos, q.data() + k * n, n);
    if (with_qd) mju_copy(d->qvel, qd.data() + k * n, n);
  }
};

// mj_rne needs the positions (mj_kinematics, mj_comPos) and velocities (mj_comVel) of mj_fwdPosition/Velocity.
NRPLANAR_BENCH_NOINLINE void run_rnea(Fixture& f, int k) {
  f.set(k);
  mju_copy(f.d->qacc, f.qdd.data() + k * f.n, f.n);
  mj_kinematics(f.m, f.d);
  mj_comPos(f.m, f.d);
  mj_comVel(f.m, f.d);
  mj_rne(f.m, f.d, 1, f.out.data());
}
// The mass matrix, as mj_fwdPosition makes it (mj_makeM runs the composite rigid body algorithm mj_crb).
NRPLANAR_BENCH_NOINLINE void run_crba(Fixture& f, int k) {
  f.set(k, false);
  mj_kinematics(f.m, f.d);
  mj_comPos(f.m, f.d);
  mj_makeM(f.m, f.d);
}
// Forward dynamics as MuJoCo does it: M, its sparse LDL' factor, the bias by RNE, and one solve.
NRPLANAR_BENCH_NOINLINE void run_aba(Fixture& f, int k) {
  f.set(k);
  mj_kinematics(f.m, f.d);
  mj_comPos(f.m, f.d);
  mj_makeM(f.m, f.d);
  mj_factorM(f.m, f.d);
  mj_comVel(f.m, f.d);
  mj_rne(f.m, f.d, 0, f.d->qfrc_bias);
  const double* tau = f.tau.data() + k * f.n;
  for (int i = 0; i < f.n; ++i) f.rhs[i] = tau[i] - f.d->qfrc_bias[i];
  mj_solveM(f.m, f.d, f.d->qacc, f.rhs.data(), 1);
}
// The bias forces qfrc_bias = C(q, qd) qd + g(q) of mj_fwdVelocity.
NRPLANAR_BENCH_NOINLINE void run_nle(Fixture& f, int k) {
  f.set(k);
  mj_kinematics(f.m, f.d);
  mj_comPos(f.m, f.d);
  mj_comVel(f.m, f.d);
  mj_rne(f.m, f.d, 0, f.d->qfrc_bias);
}
// Everything the forward step needs before the solve: kinematics, M and its factor, the bias forces.
NRPLANAR_BENCH_NOINLINE void run_all(Fixture& f, int k) {
  f.set(k);
  mj_kinematics(f.m, f.d);
  mj_comPos(f.m, f.d);
  mj_makeM(f.m, f.d);
  mj_factorM(f.m, f.d);
  mj_comVel(f.m, f.d);
  mj_rne(f.m, f.d, 0, f.d->qfrc_bias);
}

template <void (*Fn)(Fixture&, int)>
void reg(const char* op, const std::shared_ptr<Fixture>& f) {
  benchmark::RegisterBenchmark(("mujoco/" + std::string(op) + "/" + std::to_string(f->n)).c_str(),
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

Backend mujoco_backend() {
  Backend b;
  b.name = "mujoco";
  b.version = mj_versionString();
  b.all_terms = "mj_kinematics + mj_comPos + mj_makeM + mj_factorM + mj_comVel + mj_rne (M, its LDL', bias)";
  b.values = [](const Chain& c, const States& s, int k) {
    Fixture f(c, s);
    Values v;
    run_rnea(f, k);
    v.tau = f.out;
    run_all(f, k);
    v.M.assign(static_cast<size_t>(c.n) * c.n, 0.0);
    mj_fullM(f.m, f.d, v.M.data());
    v.nle.assign(f.d->qfrc_bias, f.d->qfrc_bias + c.n);
    run_aba(f, k);
    v.qdd.assign(f.d->qacc, f.d->qacc + c.n);
    f.set(k);
    mju_zero(f.d->qvel, c.n);  // gravity only: the bias forces at qd = 0
    mj_kinematics(f.m, f.d);
    mj_comPos(f.m, f.d);
    mj_comVel(f.m, f.d);
    mj_rne(f.m, f.d, 0, f.d->qfrc_bias);
    v.g.assign(f.d->qfrc_bias, f.d->qfrc_bias + c.n);
    return v;
  };
  b.register_benchmarks = [](const Chain& c, const States& s) {
    auto f = std::make_shared<Fixture>(c, s);
    reg<run_rnea>("rnea", f);
    reg<run_crba>("crba", f);
    reg<run_aba>("aba", f);
    reg<run_nle>("nle", f);
    reg<run_all>("all", f);
  };
  return b;
}

}  // namespace bench
