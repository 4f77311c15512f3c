// nrplanar side by side with Pinocchio and MuJoCo on the same planar chain, in one run: first a numerical check
// that all libraries agree (inverse dynamics, mass matrix, forward dynamics, nonlinear effects, gravity; and the
// paper's dynmodel route as a fourth opinion), then the timings, then the ratio nrplanar / other per n.
//
//   compare [--compare_md=FILE] [--compare_json=FILE] [--tolerance=1e-9] [Google Benchmark flags]
//
// Exit code 2 when the libraries disagree by more than the tolerance (nothing is timed then).
#include <Eigen/Cholesky>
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

#if defined(NRPLANAR_BENCH_HAVE_RNEA) && defined(NRPLANAR_BENCH_HAVE_CRBA) && defined(NRPLANAR_BENCH_HAVE_ABA)
#define NRPLANAR_BENCH_HAVE_RECURSIVE 1
Values recursive_values(const Chain& c, const States& s, int k) {
  Fixture f(c, s);
  Values v;
  v.tau = vec(nrplanar::rnea(f.model, f.data, f.q.col(k), f.qd.col(k), f.qdd.col(k)));
  v.M = mat(nrplanar::crba(f.model, f.data, f.q.col(k)));
  v.qdd = vec(nrplanar::aba(f.model, f.data, f.q.col(k), f.qd.col(k), f.tau.col(k)));
  v.nle = vec(nrplanar::nonlinear_effects(f.model, f.data, f.q.col(k), f.qd.col(k)));
  v.g = vec(nrplanar::gravity(f.model, f.data, f.q.col(k)));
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
// All the terms of eq. (7): H by crba, h + g by the RNEA with qdd = 0.
NRPLANAR_BENCH_NOINLINE void run_all(Fixture& f, int k) {
  nrplanar::crba(f.model, f.data, f.q.col(k));
  nrplanar::nonlinear_effects(f.model, f.data, f.q.col(k), f.qd.col(k));
}
const char* kAllTerms = "crba + nonlinear_effects (H, h + g)";
#else
// Before the recursive algorithms exist, the paper's dynmodel stands in for every operation.
NRPLANAR_BENCH_NOINLINE void run_dynmodel(Fixture& f, int k) { nrplanar::dynmodel(f.model, f.data, f.q.col(k), f.qd.col(k)); }
const char* kAllTerms = "dynmodel (x, J, Jd, H, h, g; the paper's O(n^3) route)";
#endif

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
#ifdef NRPLANAR_BENCH_HAVE_RECURSIVE
  reg<run_rnea>("rnea", f);
  reg<run_crba>("crba", f);
  reg<run_aba>("aba", f);
  reg<run_nle>("nle", f);
  reg<run_all>("all", f);
#else
  reg<run_dynmodel>("all", f);
#endif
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

// Pinocchio's and MuJoCo's ratio targets of issue 4 (nrplanar time / other time must be at most this).
double target(const std::string& lib, const std::string& op, int n) {
  if (lib == "pinocchio") {
    if (op == "rnea" || op == "aba") return n <= 4 ? 0.33 : 0.2;
    if (op == "crba") return 0.33;
    return std::nan("");
  }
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
#ifdef NRPLANAR_BENCH_HAVE_RECURSIVE
  opinions.push_back({"nrplanar", recursive_values});
#endif
  opinions.push_back({"nrplanar dynmodel", dynmodel_values});
  for (const auto& b : others) opinions.push_back({b.name, b.values});
  // qdd is checked by its residual with the reference's H and nle, ||H qdd - (tau - nle)|| / max(1, ||tau - nle||):
  // H is ill-conditioned at large n, so two correct solvers (ABA, Cholesky, LDL') differ in qdd by cond(H) eps;
  // the forward difference of qdd is printed as information and not held to the tolerance.
  const char* quantities[] = {"rnea tau", "crba M", "aba qdd residual", "nle", "gravity", "aba qdd (info only)"};
  constexpr int kGated = 5, kQuantities = 6;
  std::ostringstream check;
  check << "### Agreement check (max |a - b| / max(1, |b|), worst over 3 random states; tolerance " << tol << ")\n\n"
        << "Reference: " << opinions.front().name << ". The qdd of forward dynamics is checked by its residual "
        << "|H qdd - (tau - nle)| with the reference's H and nle; its plain difference (last row) grows with "
        << "cond(H) and is not held to the tolerance.\n\n| n | quantity |";
  for (size_t o = 1; o < opinions.size(); ++o) check << " " << opinions[o].name << " |";
  check << "\n|---:|---|";
  for (size_t o = 1; o < opinions.size(); ++o) check << "---:|";
  check << "\n";
  bool agree = true;
  double worst = 0;
  bench::Json jcheck;
  jcheck.open(nullptr, '[');
  for (int n : bench::sizes()) {
    const Chain c = bench::make_chain(n);
    const States s = bench::make_states(n);
    std::vector<std::vector<double>> err(opinions.size(), std::vector<double>(kQuantities, 0.0));
    for (int k = 0; k < 3; ++k) {
      const Values ref = opinions.front().values(c, s, k);
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> H(ref.M.data(), n, n);
      const Eigen::Map<const Vec> nle(ref.nle.data(), n), tau(s.tau_at(k), n);
      const Vec rhs = tau - nle;
      for (size_t o = 1; o < opinions.size(); ++o) {
        const Values v = opinions[o].values(c, s, k);
        const Vec residual = H * Eigen::Map<const Vec>(v.qdd.data(), n) - rhs;
        const double e[kQuantities] = {rel_err(v.tau, ref.tau), rel_err(v.M, ref.M),
                                       residual.lpNorm<Eigen::Infinity>() / std::max(1.0, rhs.lpNorm<Eigen::Infinity>()),
                                       rel_err(v.nle, ref.nle), rel_err(v.g, ref.g), rel_err(v.qdd, ref.qdd)};
        for (int q = 0; q < kQuantities; ++q) err[o][q] = std::max(err[o][q], e[q]);
      }
    }
    for (int q = 0; q < kQuantities; ++q) {
      check << "| " << n << " | " << quantities[q] << " |";
      for (size_t o = 1; o < opinions.size(); ++o) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1e", err[o][q]);
        const bool ok = q >= kGated || err[o][q] <= tol;
        check << " " << buf << (ok ? "" : " FAIL") << " |";
        if (q < kGated) {
          agree = agree && ok;
          worst = std::max(worst, err[o][q]);
        }
        jcheck.open(nullptr, '{').num("n", n).str("quantity", quantities[q]).str("reference", opinions.front().name);
        jcheck.str("other", opinions[o].name).num("rel_err", err[o][q]).boolean("gated", q < kGated).close('}');
      }
      check << "\n";
    }
  }
  jcheck.close(']');
  char wbuf[32];
  std::snprintf(wbuf, sizeof wbuf, "%.1e", worst);
  check << "\n" << (agree ? "All agree" : "DISAGREEMENT") << ": worst relative difference " << wbuf << ".\n";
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
  md << ".\n\n| n |";
  for (const auto& op : bench::compared_ops())
    for (const auto& b : others) md << " " << op << " / " << b.name << " |";
  md << "\n|---:|";
  for (size_t i = 0; i < bench::compared_ops().size() * others.size(); ++i) md << "---:|";
  md << "\n";
  int met = 0, missed = 0;
  std::ostringstream misses;
  for (int n : bench::sizes()) {
    md << "| " << n << " |";
    for (const auto& op : bench::compared_ops())
      for (const auto& b : others) {
        const double r = t("nrplanar", op, n) / t(b.name, op, n);
        const double goal = target(b.name, op, n);
        std::string mark;
        if (std::isfinite(goal) && std::isfinite(r)) {
          if (r <= goal) {
            ++met;
          } else {
            ++missed;
            mark = " (!)";
            misses << "  " << op << " vs " << b.name << " at n = " << n << ": " << bench::cell(r, 3) << " > "
                   << goal << "\n";
          }
        }
        md << " " << bench::cell(r, 3) << mark << " |";
      }
    md << "\n";
  }
  md << "\n(!) misses the issue's target (rnea, aba <= 0.2 x Pinocchio for n >= 5 and <= 0.33 x for n <= 4; crba "
     << "<= 0.33 x Pinocchio; < 1 x MuJoCo): " << met << " met, " << missed << " missed.\n";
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
