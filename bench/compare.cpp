// nrplanar side by side with Pinocchio and MuJoCo on the same planar chain, in one run: first a numerical check
// that all libraries agree (inverse dynamics, mass matrix, forward dynamics, nonlinear effects, gravity; and the
// paper's dynmodel route as a fourth opinion), then the timings, then the ratio nrplanar / other per n.
//
//   compare [--compare_md=FILE] [--compare_json=FILE] [--tolerance=1e-9] [Google Benchmark flags]
//
// Exit code 2 when the libraries disagree by more than the tolerance (nothing is timed then).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <limits>
#include <iostream>
#include <memory>

#include "algorithms.hpp"
#include "compare.hpp"

#ifndef NRPLANAR_BENCH_FLAGS
#define NRPLANAR_BENCH_FLAGS ""
#endif

namespace {

using bench::Chain;
using bench::States;
using bench::Values;
using Model = nrplanar::Model<double, Eigen::Dynamic>;
using Data = nrplanar::Data<double, Eigen::Dynamic>;
using Vec = Eigen::VectorXd;

struct Fixture {
  Model model;
  Data data;
  Eigen::MatrixXd q, qd, qdd, tau;
  Fixture(const Chain& c, const States& s)
      : model(bench::make_model<double, Eigen::Dynamic>(c)),
        data(model),
        q(c.n, States::K),
        qd(c.n, States::K),
        qdd(c.n, States::K),
        tau(c.n, States::K) {
    for (int k = 0; k < States::K; ++k)
      for (int i = 0; i < c.n; ++i) {
        q(i, k) = s.q_at(k)[i];
        qd(i, k) = s.qd_at(k)[i];
        qdd(i, k) = s.qdd_at(k)[i];
        tau(i, k) = s.tau_at(k)[i];
      }
  }
};

std::vector<double> vec(const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
std::vector<double> mat(const Eigen::MatrixXd& M) {
  std::vector<double> out;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) out.push_back(M(i, j));
  return out;
}

// The paper's route: H, h, g by dynmodel, then tau = H qdd + h + g and qdd = H^-1 (tau - h - g).
Values dynmodel_values(const Chain& c, const States& s, int k) {
  Fixture f(c, s);
  nrplanar::dynmodel(f.model, f.data, f.q.col(k), f.qd.col(k));
  Values v;
  v.M = mat(f.data.H);
  const Vec hg = f.data.h + f.data.g;
  v.nle = vec(hg);
  v.g = vec(f.data.g);
  v.tau = vec(f.data.H * f.qdd.col(k) + hg);
  v.qdd = vec(f.data.H.llt().solve(f.tau.col(k) - hg));
  return v;
}

Values recursive_values(const Chain& c, const States& s, int k) {
  Fixture f(c, s);
  Values v;
  v.tau = vec(nrplanar::rnea(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k)));
  v.M = mat(nrplanar::crba(f.model, f.data, f.q.col(k)));
  v.qdd = vec(nrplanar::aba(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k)));
  v.nle = vec(nrplanar::nonlinear_effects(f.model, f.data, f.q.col(k), f.qd.col(k)));
  v.g = vec(nrplanar::gravity(f.model, f.data, f.q.col(k)));
  nrplanar::rnea_derivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k));
  v.dtau_dq = mat(f.data.dtau_dq);
  v.dtau_dqd = mat(f.data.dtau_dqd);
  nrplanar::aba_derivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k));
  v.dqdd_dq = mat(f.data.dqdd_dq);
  v.dqdd_dqd = mat(f.data.dqdd_dqd);
  return v;
}

NRPLANAR_BENCH_NOINLINE void run_rnea(Fixture& f, int k) {
  nrplanar::rnea(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_crba(Fixture& f, int k) { nrplanar::crba(f.model, f.data, f.q.col(k)); }
NRPLANAR_BENCH_NOINLINE void run_aba(Fixture& f, int k) {
  nrplanar::aba(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_nle(Fixture& f, int k) {
  nrplanar::nonlinear_effects(f.model, f.data, f.q.col(k), f.qd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_rnea_derivatives(Fixture& f, int k) {
  nrplanar::rnea_derivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k));
}
NRPLANAR_BENCH_NOINLINE void run_aba_derivatives(Fixture& f, int k) {
  nrplanar::aba_derivatives(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k));
}
// All the terms of eq. (7): H by crba, h + g by the RNEA with qdd = 0.
NRPLANAR_BENCH_NOINLINE void run_all(Fixture& f, int k) {
  nrplanar::crba(f.model, f.data, f.q.col(k));
  nrplanar::nonlinear_effects(f.model, f.data, f.q.col(k), f.qd.col(k));
}
const char* kAllTerms = "crba + nonlinear_effects (H, h + g)";

template <void (*Fn)(Fixture&, int)>
void reg(const char* op, const std::shared_ptr<Fixture>& f) {
  benchmark::RegisterBenchmark(("nrplanar/" + std::string(op) + "/" + std::to_string(f->model.n())).c_str(),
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

void register_nrplanar(const Chain& c, const States& s) {
  auto f = std::make_shared<Fixture>(c, s);
  reg<run_rnea>("rnea", f);
  reg<run_crba>("crba", f);
  reg<run_aba>("aba", f);
  reg<run_nle>("nle", f);
  reg<run_all>("all", f);
  reg<run_rnea_derivatives>("rnea_derivatives", f);
  reg<run_aba_derivatives>("aba_derivatives", f);
}

/// max |a - b| / max(1, max |b|)
double rel_err(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
  double d = 0, s = 1;
  for (size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    s = std::max(s, std::abs(b[i]));
  }
  return d / s;
}

struct Opinion {
  std::string name;
  std::function<Values(const Chain&, const States&, int)> values;
};

// Pinocchio's and MuJoCo's ratio targets of issues 4 and 17 (nrplanar time / other time must be at most this).
double target(const std::string& lib, const std::string& op, int n) {
  if (lib == "pinocchio") {
    if (op == "rnea" || op == "aba") return n <= 4 ? 0.33 : 0.2;
    if (op == "crba") return 0.33;
    if (op == "rnea_derivatives") return 1.0;  // faster than computeRNEADerivatives at every n
    return std::nan("");
  }
  if (op == "rnea_derivatives" || op == "aba_derivatives") return std::nan("");  // no target
  return 1.0;  // faster than MuJoCo everywhere
}

}  // namespace

int main(int argc, char** argv) {
  const std::string md_path = bench::take_flag(&argc, argv, "compare_md");
  const std::string json_path = bench::take_flag(&argc, argv, "compare_json");
  const double tol = std::stod(bench::take_flag(&argc, argv, "tolerance", "1e-9"));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::vector<bench::Backend> others;
#ifdef NRPLANAR_BENCH_HAVE_PINOCCHIO
  others.push_back(bench::pinocchio_backend());
#endif
#ifdef NRPLANAR_BENCH_HAVE_MUJOCO
  others.push_back(bench::mujoco_backend());
#endif

  // 1. The check: every opinion against the first one, at three states per n.
  std::vector<Opinion> opinions;
  opinions.push_back({"nrplanar", recursive_values});
  opinions.push_back({"nrplanar dynmodel", dynmodel_values});
  for (const auto& b : others) opinions.push_back({b.name, b.values});
  // Forward dynamics and its derivatives solve with H, which is ill-conditioned at large n: two correct solvers
  // (ABA, Cholesky, LDL') differ there by about cond(H) eps. So qdd is held to the tolerance through its residual
  // |H qdd - (tau - nle)| with the reference's H and nle, and the plain differences of qdd, dqdd/dq and dqdd/dqd
  // to max(tolerance, 100 cond(H) eps).
  enum Gate { kTol, kCond };
  struct Quantity {
    const char* name;
    std::vector<double> Values::*field;  // nullptr: the residual of qdd
    Gate gate;
  };
  const Quantity quantities[] = {{"rnea tau", &Values::tau, kTol},          {"crba M", &Values::M, kTol},
                                 {"aba qdd residual", nullptr, kTol},        {"aba qdd", &Values::qdd, kCond},
                                 {"nle", &Values::nle, kTol},                {"gravity", &Values::g, kTol},
                                 {"rnea dtau/dq", &Values::dtau_dq, kTol},   {"rnea dtau/dqd", &Values::dtau_dqd, kTol},
                                 {"aba dqdd/dq", &Values::dqdd_dq, kCond},   {"aba dqdd/dqd", &Values::dqdd_dqd, kCond}};
  constexpr int kQuantities = sizeof(quantities) / sizeof(quantities[0]);
  std::ostringstream check;
  check << "### Agreement check (max |a - b| / max(1, |b|), worst over 3 random states; tolerance " << tol << ")\n\n"
        << "Reference: " << opinions.front().name << ". Forward dynamics solves with H, whose condition number grows "
        << "fast with n, so qdd is held to the tolerance by its residual |H qdd - (tau - nle)| (reference H, nle), "
        << "and the plain differences of qdd, dqdd/dq, dqdd/dqd to max(tolerance, 100 cond(H) eps) (column cond(H)). "
        << "'-': not offered by that library.\n\n| n | cond(H) | quantity |";
  for (size_t o = 1; o < opinions.size(); ++o) check << " " << opinions[o].name << " |";
  check << "\n|---:|---:|---|";
  for (size_t o = 1; o < opinions.size(); ++o) check << "---:|";
  check << "\n";
  bool agree = true;
  double worst = 0;
  bench::Json jcheck;
  jcheck.open(nullptr, '[');
  for (int n : bench::sizes()) {
    const Chain c = bench::make_chain(n);
    const States s = bench::make_states(n);
    std::vector<std::vector<double>> err(opinions.size(), std::vector<double>(kQuantities, -1.0));
    double cond = 1;
    for (int k = 0; k < 3; ++k) {
      const Values ref = opinions.front().values(c, s, k);
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> H(ref.M.data(), n, n);
      const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues();
      cond = std::max(cond, ev(n - 1) / ev(0));
      const Eigen::Map<const Vec> nle(ref.nle.data(), n), tau(s.tau_at(k), n);
      const Vec rhs = tau - nle;
      for (size_t o = 1; o < opinions.size(); ++o) {
        const Values v = opinions[o].values(c, s, k);
        for (int q = 0; q < kQuantities; ++q) {
          double e;
          if (!quantities[q].field) {
            const Vec residual = H * Eigen::Map<const Vec>(v.qdd.data(), n) - rhs;
            e = residual.lpNorm<Eigen::Infinity>() / std::max(1.0, rhs.lpNorm<Eigen::Infinity>());
          } else {
            const auto& a = v.*(quantities[q].field);
            const auto& b = ref.*(quantities[q].field);
            if (a.empty() || b.empty()) continue;  // not offered
            e = rel_err(a, b);
          }
          err[o][q] = std::max(err[o][q], e);
        }
      }
    }
    const double cond_tol = std::max(tol, 100 * cond * std::numeric_limits<double>::epsilon());
    for (int q = 0; q < kQuantities; ++q) {
      char cbuf[32];
      std::snprintf(cbuf, sizeof cbuf, "%.1e", cond);
      check << "| " << n << " | " << cbuf << " | " << quantities[q].name << " |";
      for (size_t o = 1; o < opinions.size(); ++o) {
        if (err[o][q] < 0) {
          check << " - |";
          continue;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1e", err[o][q]);
        const double allowed = quantities[q].gate == kTol ? tol : cond_tol;
        const bool ok = err[o][q] <= allowed;
        check << " " << buf << (ok ? "" : " FAIL") << " |";
        agree = agree && ok;
        if (quantities[q].gate == kTol) worst = std::max(worst, err[o][q]);
        jcheck.open(nullptr, '{').num("n", n).str("quantity", quantities[q].name).str("reference", opinions.front().name);
        jcheck.str("other", opinions[o].name).num("rel_err", err[o][q]).num("allowed", allowed).num("cond_H", cond);
        jcheck.close('}');
      }
      check << "\n";
    }
  }
  jcheck.close(']');
  char wbuf[32];
  std::snprintf(wbuf, sizeof wbuf, "%.1e", worst);
  check << "\n" << (agree ? "All agree" : "DISAGREEMENT") << ": worst relative difference " << wbuf
        << " over the quantities held to the tolerance itself.\n";
  std::cout << check.str() << std::endl;
  if (!agree) {
    std::cerr << "compare: the libraries disagree; not timing.\n";
    return 2;
  }

  // 2. The timings, library after library for each n, so that each ratio compares neighbours in time.
  for (int n : bench::sizes()) {
    const Chain c = bench::make_chain(n);
    const States s = bench::make_states(n);
    register_nrplanar(c, s);
    for (const auto& b : others) b.register_benchmarks(c, s);
  }
  bench::CaptureReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  // 3. The report.
  auto t = [&](const std::string& lib, const std::string& op, int n) {
    const auto* r = reporter.find(lib + "/" + op + "/" + std::to_string(n));
    return r ? r->ns : std::nan("");
  };
  std::ostringstream md;
  md << "### nrplanar vs " << (others.empty() ? std::string("(no other library found)") : std::string());
  for (size_t i = 0; i < others.size(); ++i) md << (i ? " and " : "") << others[i].name << " " << others[i].version;
  md << ": ratio of times nrplanar / other (< 1: nrplanar is faster)\n\n"
     << "Same chain in every library (n revolute joints about z, links along x, gravity -y), dynamic sizes, "
     << NRPLANAR_BENCH_FLAGS << ", CPU ns per call (minimum over repetitions of the mean).\n"
     << "all = nrplanar " << kAllTerms;
  for (const auto& b : others) md << "; " << b.name << " " << b.all_terms;
  // the (op, library) pairs that were timed at all
  std::vector<std::pair<std::string, const bench::Backend*>> pairs;
  for (const auto& op : bench::compared_ops())
    for (const auto& b : others)
      for (int n : bench::sizes())
        if (std::isfinite(t(b.name, op, n)) && std::isfinite(t("nrplanar", op, n))) {
          pairs.emplace_back(op, &b);
          break;
        }
  md << ".\n\n| n |";
  for (const auto& [op, b] : pairs) md << " " << op << " / " << b->name << " |";
  md << "\n|---:|";
  for (size_t i = 0; i < pairs.size(); ++i) md << "---:|";
  md << "\n";
  int met = 0, missed = 0;
  std::ostringstream misses;
  for (int n : bench::sizes()) {
    md << "| " << n << " |";
    for (const auto& [op, b] : pairs) {
      const double r = t("nrplanar", op, n) / t(b->name, op, n);
      const double goal = target(b->name, op, n);
      std::string mark;
      if (std::isfinite(goal) && std::isfinite(r)) {
        if (r <= goal) {
          ++met;
        } else {
          ++missed;
          mark = " (!)";
          misses << "  " << op << " vs " << b->name << " at n = " << n << ": " << bench::cell(r, 3) << " > " << goal
                 << "\n";
        }
      }
      md << " " << bench::cell(r, 3) << mark << " |";
    }
    md << "\n";
  }
  md << "\n(!) misses the issues' target (rnea, aba <= 0.2 x Pinocchio for n >= 5 and <= 0.33 x for n <= 4; crba "
     << "<= 0.33 x Pinocchio; rnea_derivatives < 1 x Pinocchio; < 1 x MuJoCo; aba_derivatives has no ratio target, "
     << "it is to be O(n^2)): " << met << " met, " << missed << " missed.\n";
  if (missed) md << "\nMissed:\n\n```\n" << misses.str() << "```\n";
  md << "\n### Times (ns per call)\n\n| n | op | nrplanar |";
  for (const auto& b : others) md << " " << b.name << " |";
  md << "\n|---:|---|---:|";
  for (size_t i = 0; i < others.size(); ++i) md << "---:|";
  md << "\n";
  for (int n : bench::sizes())
    for (const auto& op : bench::compared_ops()) {
      md << "| " << n << " | " << op << " | " << bench::cell(t("nrplanar", op, n)) << " |";
      for (const auto& b : others) md << " " << bench::cell(t(b.name, op, n)) << " |";
      md << "\n";
    }
  const std::string report = check.str() + "\n" + md.str();
  std::cout << "\n" << md.str() << std::flush;
  if (!md_path.empty()) std::ofstream(md_path) << report;
  if (!json_path.empty()) {
    bench::Json j;
    j.open(nullptr, '{').str("flags", NRPLANAR_BENCH_FLAGS).num("tolerance", tol).boolean("agree", agree);
    j.num("worst_rel_err", worst).str("nrplanar_all_terms", kAllTerms).open("libraries", '[');
    for (const auto& b : others) j.open(nullptr, '{').str("name", b.name).str("version", b.version).str("all_terms", b.all_terms).close('}');
    j.close(']').open("times", '[');
    for (const auto& [name, r] : reporter.results) j.open(nullptr, '{').str("name", name).num("ns", r.ns).num("real_ns", r.real_ns).close('}');
    j.close(']').open("ratios", '[');
    for (int n : bench::sizes())
      for (const auto& op : bench::compared_ops())
        for (const auto& b : others) {
          const double r = t("nrplanar", op, n) / t(b.name, op, n);
          j.open(nullptr, '{').num("n", n).str("op", op).str("other", b.name).num("ratio", r);
          j.num("target", target(b.name, op, n)).close('}');
        }
    j.close(']');
    std::ofstream(json_path) << j.text() << ",\"check\":" << jcheck.text() << "}\n";
  }
  return 0;
}
