/// @file compare.hpp
/// The interface between bench/compare.cpp (nrplanar, the checks and the report) and one translation unit per
/// other library (compare_pinocchio.cpp, compare_mujoco.cpp), which never see nrplanar's headers: each backend
/// builds the same planar chain in its own library, returns the values at a state for the check, and registers
/// its own Google Benchmark loops, so no indirect call sits inside a timed loop.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace bench {

/// The operations compared; a backend registers "<library>/<op>/<n>" for those it has (MuJoCo has no analytical
/// derivatives).
inline const std::vector<std::string>& compared_ops() {
  static const std::vector<std::string> ops{"rnea", "crba", "aba", "nle", "all", "rnea_derivatives",
                                            "aba_derivatives"};
  return ops;
}

/// The values of one library at one state (row-major n x n for M).
struct Values {
  std::vector<double> tau;  ///< inverse dynamics at (q, qd, qdd)
  std::vector<double> M;    ///< joint-space inertia matrix at q, both triangles
  std::vector<double> qdd;  ///< forward dynamics at (q, qd, tau)
  std::vector<double> nle;  ///< nonlinear effects (Coriolis, centrifugal, gravity) at (q, qd)
  std::vector<double> g;    ///< gravity torques at q
  std::vector<double> dtau_dq, dtau_dqd;  ///< derivatives of tau at (q, qd, qdd), row-major; empty if not offered
  std::vector<double> dqdd_dq, dqdd_dqd;  ///< derivatives of qdd at (q, qd, tau), row-major; empty if not offered
};

struct Backend {
  std::string name;     ///< "pinocchio", "mujoco"
  std::string version;  ///< the library's version string
  std::string all_terms;  ///< what "all" runs in this library
  std::function<Values(const Chain&, const States&, int k)> values;
  std::function<void(const Chain&, const States&)> register_benchmarks;
};

#ifdef NRPLANAR_BENCH_HAVE_PINOCCHIO
Backend pinocchio_backend();
#endif
#ifdef NRPLANAR_BENCH_HAVE_MUJOCO
Backend mujoco_backend();
#endif

}  // namespace bench
