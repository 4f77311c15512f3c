/// @file bench_common.hpp
/// Shared by the bench binaries: the planar chain every library is given, random states, a reporter that keeps
/// the per-call times, the log-log slope and a small JSON writer. Free of Eigen and nrplanar, so the Pinocchio and
/// MuJoCo translation units can include it too.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#if defined(__GNUC__)
#define NRPLANAR_BENCH_NOINLINE __attribute__((noinline))
#else
#define NRPLANAR_BENCH_NOINLINE
#endif

namespace bench {

/// The n-R chain of every benchmark: link i (0-based) has length L, centre of mass at lc from its joint, mass m,
/// inertia I about its centre of mass; gravity g0 along -y in the x-y plane, no friction, no load.
struct Chain {
  int n = 0;
  std::vector<double> L, lc, m, I;
  double g0 = 9.81;
};

inline Chain make_chain(int n) {
  Chain c;
  c.n = n;
  for (int i = 0; i < n; ++i) {
    const double L = 0.4 + 0.05 * (i % 4);
    const double m = 1.0 + 0.1 * (i % 3);
    c.L.push_back(L);
    c.lc.push_back(0.45 * L);
    c.m.push_back(m);
    c.I.push_back(m * L * L / 12.0);
  }
  return c;
}

/// K random states (q, qd, qdd, tau), each entry uniform in [-1, 1], stored state after state (n values each).
struct States {
  static constexpr int K = 16;  ///< the benchmark loops cycle through K states
  int n = 0;
  std::vector<double> q, qd, qdd, tau;
  const double* q_at(int k) const { return q.data() + k * n; }
  const double* qd_at(int k) const { return qd.data() + k * n; }
  const double* qdd_at(int k) const { return qdd.data() + k * n; }
  const double* tau_at(int k) const { return tau.data() + k * n; }
};

inline States make_states(int n, unsigned seed = 1) {
  States s;
  s.n = n;
  std::mt19937 rng(seed * 1000u + static_cast<unsigned>(n));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto* v : {&s.q, &s.qd, &s.qdd, &s.tau})
    for (int i = 0; i < States::K * n; ++i) v->push_back(u(rng));
  return s;
}

/// The sizes of the paper's Table 1 plus two larger ones, and the ones with a fixed-size instantiation.
inline const std::vector<int>& sizes() {
  static const std::vector<int> ns{2, 3, 4, 5, 10, 20, 50, 100};
  return ns;
}

/// One measured benchmark: per-call CPU time (the bench's figure) and real time in ns, of the repetition with the
/// least CPU time. CPU time, because on a shared machine the real time also counts the time the benchmark thread
/// waits for a core.
struct Timing {
  double ns = 0;  ///< CPU time per call
  double real_ns = 0, cpu_ns = 0;
  long long iterations = 0;
};

/// Forwards to the console reporter and keeps the per-call time of every run (the minimum over repetitions,
/// which is the least disturbed by other processes on a shared machine).
class CaptureReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, Timing> results;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
      const double k = 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const double real = r.GetAdjustedRealTime() * k, cpu = r.GetAdjustedCPUTime() * k;
      const std::string name = r.run_name.str();
      auto it = results.find(name);
      if (it == results.end() || cpu < it->second.cpu_ns) results[name] = Timing{cpu, real, cpu, (long long)r.iterations};
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const Timing* find(const std::string& name) const {
    auto it = results.find(name);
    return it == results.end() ? nullptr : &it->second;
  }
};

/// Least-squares slope of log(y) against log(x) over the points with x >= xmin and y > 0 (NaN with < 2 points).
inline double loglog_slope(const std::vector<double>& x, const std::vector<double>& y, double xmin = 5) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (x[i] < xmin || !(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
    ++k;
  }
  if (k < 2) return std::nan("");
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

/// Formats a number for a table cell ("-" for NaN or negative, i.e. not measured).
inline std::string cell(double v, int precision = 3) {
  if (!(v >= 0) || std::isnan(v)) return "-";
  char buf[64];
  if (v != 0 && (v >= 1e6 || v < 1e-2))
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  else if (v >= 100)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

/// A minimal JSON writer: values are added in order, objects and arrays nest.
class Json {
 public:
  Json& open(const char* key, char bracket) { sep(key); os_ << bracket; first_ = true; return *this; }
  Json& close(char bracket) { os_ << bracket; first_ = false; return *this; }
  Json& num(const char* key, double v) {
    sep(key);
    if (std::isfinite(v)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.9g", v);
      os_ << buf;
    } else {
      os_ << "null";
    }
    return *this;
  }
  Json& str(const char* key, const std::string& v) {
    sep(key);
    os_ << '"';
    for (char ch : v) {
      if (ch == '"' || ch == '\\') os_ << '\\';
      os_ << ch;
    }
    os_ << '"';
    return *this;
  }
  Json& boolean(const char* key, bool v) { sep(key); os_ << (v ? "true" : "false"); return *this; }
  std::string text() const { return os_.str(); }
  bool write(const std::string& path) const {
    std::ofstream f(path);
    f << text() << "\n";
    return static_cast<bool>(f);
  }

 private:
  void sep(const char* key) {
    if (!first_) os_ << ",";
    first_ = false;
    if (key) os_ << '"' << key << "\":";
  }
  std::ostringstream os_;
  bool first_ = true;
};

/// Removes "--name=value" from argv (before benchmark::Initialize sees it) and returns value, or def.
inline std::string take_flag(int* argc, char** argv, const std::string& name, const std::string& def = "") {
  std::string value = def;
  const std::string prefix = "--" + name + "=";
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(prefix, 0) == 0)
      value = a.substr(prefix.size());
    else
      argv[out++] = argv[i];
  }
  *argc = out;
  return value;
}

}  // namespace bench
