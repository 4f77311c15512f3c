// The paper's Table 1, reproduced: per-call time and exact operation count of kinmodel and dynmodel (and of the
// recursive algorithms) for n = 2, 3, 4, 5, 10, 20, 50, 100, with fixed N and dynamic N side by side for n <= 20,
// the log-log growth exponents for n >= 5, and the paper's own figures (Pentium 90 MHz, MATLAB) beside ours.
//
//   table1 [--table_md=FILE] [--table_json=FILE] [Google Benchmark flags, e.g. --benchmark_min_time=0.1
//          --benchmark_repetitions=3 --benchmark_out=raw.json --benchmark_out_format=json]
//
// Times are the per-call CPU time, the minimum over repetitions of the mean; the counts come from running the same
// templates once on nrplanar::OpCounter (every +, -, *, / and each sin, cos, sqrt counted, no estimates).
#include <nrplanar/scalar/op_counter.hpp>

#include <iostream>
#include <memory>
#include <utility>

#include "algorithms.hpp"

#ifndef NRPLANAR_BENCH_FLAGS
#define NRPLANAR_BENCH_FLAGS ""
#endif

namespace {

using bench::Chain;
using bench::States;

// The paper's Table 1 (PC-Pentium/90 MHz, MATLAB): n, dynmodel ms, dynmodel FPO, kinmodel ms, kinmodel FPO.
struct PaperRow {
  int n;
  double dyn_ms, dyn_fpo, kin_ms, kin_fpo;
};
constexpr PaperRow kPaper[] = {{2, 18, 422, 5, 74},          {3, 30, 1426, 9, 152},       {4, 46, 3694, 12, 258},
                               {5, 67, 8054, 17, 392},       {10, 271, 105614, 55, 1482}, {20, 1543, 1560734, 197, 5762}};
const PaperRow* paper_row(int n) {
  for (const auto& r : kPaper)
    if (r.n == n) return &r;
  return nullptr;
}

std::string bench_name(const char* algo, bool fixed, int n) {
  return std::string(algo) + (fixed ? "/fixed/" : "/dynamic/") + std::to_string(n);
}

template <typename Algo, int N>
void register_timing(int n) {
  struct Fixture {
    nrplanar::Model<double, N> model;
    nrplanar::Data<double, N> data;
    Eigen::Matrix<double, N, Eigen::Dynamic> q, qd, qdd, tau;
    explicit Fixture(int n)
        : model(bench::make_model<double, N>(bench::make_chain(n))),
          data(model),
          q(n, States::K),
          qd(n, States::K),
          qdd(n, States::K),
          tau(n, States::K) {
      const States s = bench::make_states(n);
      for (int k = 0; k < States::K; ++k)
        for (int i = 0; i < n; ++i) {
          q(i, k) = s.q_at(k)[i];
          qd(i, k) = s.qd_at(k)[i];
          qdd(i, k) = s.qdd_at(k)[i];
          tau(i, k) = s.tau_at(k)[i];
        }
    }
  };
  auto fx = std::make_shared<Fixture>(n);
  benchmark::RegisterBenchmark(bench_name(Algo::name, N != Eigen::Dynamic, n).c_str(),
                               [fx](benchmark::State& st) {
                                 int k = 0;
                                 for (auto _ : st) {
                                   bench::call<Algo>(fx->model, fx->data, fx->q.col(k), fx->qd.col(k), fx->qdd.col(k),
                                                     fx->tau.col(k));
                                   benchmark::ClobberMemory();
                                   k = (k + 1) % States::K;
                                 }
                               })
      ->Unit(benchmark::kNanosecond);
}

template <typename Algo, int... Ns>
void register_fixed(int n, std::integer_sequence<int, Ns...>) {
  ((n == Ns ? register_timing<Algo, Ns>(n) : void()), ...);
}

template <typename Algo>
nrplanar::OpCounts count_ops(int n) {
  using C = nrplanar::OpCounter;
  const auto model = bench::make_model<C, Eigen::Dynamic>(bench::make_chain(n));
  nrplanar::Data<C, Eigen::Dynamic> data(model);
  const States s = bench::make_states(n);
  Eigen::Matrix<C, Eigen::Dynamic, 1> q(n), qd(n), qdd(n), tau(n);
  for (int i = 0; i < n; ++i) {
    q(i) = s.q[i];
    qd(i) = s.qd[i];
    qdd(i) = s.qdd[i];
    tau(i) = s.tau[i];
  }
  nrplanar::OpCounts::reset();
  Algo::run(model, data, q, qd, qdd, tau);
  return nrplanar::OpCounts::snapshot();
}

struct Row {  // one algorithm at one n
  double fixed_ns = -1, dynamic_ns = -1;
  nrplanar::OpCounts ops;
};
struct AlgoResult {
  std::string name;
  double expected = 0;
  std::map<int, Row> rows;
  double time_exponent = 0, ops_exponent = 0, fixed_time_exponent = 0;
  double time_slope_top = 0, ops_slope_top = 0;  ///< the local slope between n = 50 and n = 100
};

std::string cpu_name() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string markdown(const std::vector<AlgoResult>& all) {
  std::ostringstream os;
  auto find = [&](const std::string& name) -> const AlgoResult* {
    for (const auto& a : all)
      if (a.name == name) return &a;
    return nullptr;
  };
  const AlgoResult& dyn = *find("dynmodel");
  const AlgoResult& kin = *find("kinmodel");
  os << "### Table 1: execution time and number of operations versus number of DOF\n\n"
     << "Paper: PC-Pentium/90 MHz, MATLAB (ms, MATLAB flops). Ours: " << cpu_name() << ", C++ "
     << NRPLANAR_BENCH_FLAGS << " (CPU ns per call, the minimum over repetitions; fixed N = compile-time size, dynamic N = Eigen::Dynamic; flops = "
     << "exact count of +, -, *, / on nrplanar::OpCounter, plus n sin and n cos).\n\n"
     << "| n | dynmodel paper (ms) | paper FPO | ours fixed (ns) | ours dynamic (ns) | ours flops | paper / ours "
     << "| kinmodel paper (ms) | paper FPO | ours fixed (ns) | ours dynamic (ns) | ours flops | paper / ours |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (int n : bench::sizes()) {
    const PaperRow* p = paper_row(n);
    const Row& d = dyn.rows.at(n);
    const Row& k = kin.rows.at(n);
    auto speedup = [&](double paper_ms, const Row& r) {
      const double ours = r.fixed_ns > 0 ? r.fixed_ns : r.dynamic_ns;
      return p && ours > 0 ? bench::cell(paper_ms * 1e6 / ours, 3) : std::string("-");
    };
    os << "| " << n << " | " << (p ? bench::cell(p->dyn_ms) : "-") << " | " << (p ? bench::cell(p->dyn_fpo) : "-")
       << " | " << bench::cell(d.fixed_ns) << " | " << bench::cell(d.dynamic_ns) << " | " << d.ops.flops() << " | "
       << (p ? speedup(p->dyn_ms, d) : "-") << " | " << (p ? bench::cell(p->kin_ms) : "-") << " | "
       << (p ? bench::cell(p->kin_fpo) : "-") << " | " << bench::cell(k.fixed_ns) << " | "
       << bench::cell(k.dynamic_ns) << " | " << k.ops.flops() << " | " << (p ? speedup(p->kin_ms, k) : "-") << " |\n";
  }
  std::vector<double> pn, pd, pdf, pk, pkf;
  for (const auto& r : kPaper) {
    pn.push_back(r.n);
    pd.push_back(r.dyn_ms);
    pdf.push_back(r.dyn_fpo);
    pk.push_back(r.kin_ms);
    pkf.push_back(r.kin_fpo);
  }
  os << "\n### Growth exponents (log-log least-squares slope over n >= 5)\n\n"
     << "| algorithm | expected | time, dynamic N (n = 5..100) | within 0.3 | time, fixed N (n = 5..20) | "
     << "flops (n = 5..100) | time, slope 50 -> 100 | flops, slope 50 -> 100 | paper time (n = 5..20) | "
     << "paper FPO (n = 5..20) |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& a : all) {
    os << "| " << a.name << " | " << a.expected << " | " << bench::cell(a.time_exponent, 3) << " | "
       << (std::abs(a.time_exponent - a.expected) <= 0.3 ? "yes" : "no") << " | "
       << bench::cell(a.fixed_time_exponent, 3) << " | " << bench::cell(a.ops_exponent, 3) << " | "
       << bench::cell(a.time_slope_top, 3) << " | " << bench::cell(a.ops_slope_top, 3) << " | ";
    if (a.name == "dynmodel")
      os << bench::cell(bench::loglog_slope(pn, pd), 3) << " | " << bench::cell(bench::loglog_slope(pn, pdf), 3);
    else if (a.name == "kinmodel")
      os << bench::cell(bench::loglog_slope(pn, pk), 3) << " | " << bench::cell(bench::loglog_slope(pn, pkf), 3);
    else
      os << "- | -";
    os << " |\n";
  }
  if (all.size() > 2) {
    auto header = [&](const char* title) {
      os << "\n### " << title << "\n\n| n |";
      for (const auto& a : all) os << " " << a.name << " |";
      os << "\n|---:|";
      for (size_t i = 0; i < all.size(); ++i) os << "---:|";
      os << "\n";
    };
    header("All algorithms: CPU ns per call, fixed N / dynamic N");
    for (int n : bench::sizes()) {
      os << "| " << n << " |";
      for (const auto& a : all) {
        const Row& r = a.rows.at(n);
        os << " " << (r.fixed_ns > 0 ? bench::cell(r.fixed_ns) + " / " : std::string()) << bench::cell(r.dynamic_ns)
           << " |";
      }
      os << "\n";
    }
    header("All algorithms: flops (+, -, *, / counted on OpCounter; each also takes n sin and n cos)");
    for (int n : bench::sizes()) {
      os << "| " << n << " |";
      for (const auto& a : all) os << " " << a.rows.at(n).ops.flops() << " |";
      os << "\n";
    }
    os << "\nOther operations at n = 100 (sin, cos, sqrt, other functions): ";
    for (const auto& a : all) {
      const auto& o = a.rows.at(100).ops;
      os << a.name << " " << o.sin << ", " << o.cos << ", " << o.sqrt << ", " << (o.functions() - o.sin - o.cos - o.sqrt)
         << "; ";
    }
    os << "\n";
  }
  return os.str();
}

std::string json(const std::vector<AlgoResult>& all) {
  bench::Json j;
  j.open(nullptr, '{').str("cpu", cpu_name()).str("flags", NRPLANAR_BENCH_FLAGS);
  j.open("paper", '[');
  for (const auto& r : kPaper) {
    j.open(nullptr, '{').num("n", r.n).num("dynmodel_ms", r.dyn_ms).num("dynmodel_fpo", r.dyn_fpo);
    j.num("kinmodel_ms", r.kin_ms).num("kinmodel_fpo", r.kin_fpo).close('}');
  }
  j.close(']').open("algorithms", '[');
  for (const auto& a : all) {
    j.open(nullptr, '{').str("name", a.name).num("expected_exponent", a.expected);
    j.num("time_exponent", a.time_exponent).num("fixed_time_exponent", a.fixed_time_exponent);
    j.num("ops_exponent", a.ops_exponent).num("time_slope_50_100", a.time_slope_top);
    j.num("ops_slope_50_100", a.ops_slope_top).open("rows", '[');
    for (const auto& [n, r] : a.rows) {
      j.open(nullptr, '{').num("n", n).num("fixed_ns", r.fixed_ns > 0 ? r.fixed_ns : std::nan(""));
      j.num("dynamic_ns", r.dynamic_ns > 0 ? r.dynamic_ns : std::nan("")).num("flops", double(r.ops.flops()));
      j.num("add", double(r.ops.add)).num("sub", double(r.ops.sub)).num("mul", double(r.ops.mul));
      j.num("div", double(r.ops.div)).num("neg", double(r.ops.neg)).num("sqrt", double(r.ops.sqrt));
      j.num("sin", double(r.ops.sin)).num("cos", double(r.ops.cos)).num("other_functions",
                                                                          double(r.ops.functions() - r.ops.sqrt - r.ops.sin - r.ops.cos));
      j.close('}');
    }
    j.close(']').close('}');
  }
  j.close(']').close('}');
  return j.text();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string md_path = bench::take_flag(&argc, argv, "table_md");
  const std::string json_path = bench::take_flag(&argc, argv, "table_json");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::vector<AlgoResult> all;
  bench::for_each_algorithm([&](auto* tag) {
    using Algo = std::remove_pointer_t<decltype(tag)>;
    AlgoResult a;
    a.name = Algo::name;
    a.expected = Algo::expected_exponent;
    for (int n : bench::sizes()) {
      register_fixed<Algo>(n, std::integer_sequence<int, 2, 3, 4, 5, 10, 20>{});  // the fixed-N sizes
      register_timing<Algo, Eigen::Dynamic>(n);
      a.rows[n].ops = count_ops<Algo>(n);
    }
    all.push_back(std::move(a));
  });

  bench::CaptureReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  for (auto& a : all) {
    std::vector<double> ns, t, tf, nf, ops;
    for (auto& [n, r] : a.rows) {
      if (const auto* f = reporter.find(bench_name(a.name.c_str(), true, n))) r.fixed_ns = f->ns;
      if (const auto* d = reporter.find(bench_name(a.name.c_str(), false, n))) r.dynamic_ns = d->ns;
      ns.push_back(n);
      t.push_back(r.dynamic_ns);
      ops.push_back(double(r.ops.flops()));
      if (r.fixed_ns > 0) {
        nf.push_back(n);
        tf.push_back(r.fixed_ns);
      }
    }
    a.time_exponent = bench::loglog_slope(ns, t);
    a.fixed_time_exponent = bench::loglog_slope(nf, tf);
    a.ops_exponent = bench::loglog_slope(ns, ops);
    const std::vector<double> top_n{50, 100};
    a.time_slope_top = bench::loglog_slope(top_n, {a.rows[50].dynamic_ns, a.rows[100].dynamic_ns});
    a.ops_slope_top = bench::loglog_slope(top_n, {double(a.rows[50].ops.flops()), double(a.rows[100].ops.flops())});
  }
  const std::string md = markdown(all);
  std::cout << "\n" << md << std::flush;
  if (!md_path.empty()) std::ofstream(md_path) << md;
  if (!json_path.empty()) std::ofstream(json_path) << json(all) << "\n";
  return 0;
}
