/// @file algorithms.hpp
/// The nrplanar algorithms the bench times and counts, one struct each with a generic `run` that works for any
/// Scalar and N (double for timing, nrplanar::OpCounter for counting).
#pragma once

#include <nrplanar/nrplanar.hpp>

#include <tuple>

#include "bench_common.hpp"

namespace bench {

/// The bench's model of a Chain on any scalar and N.
template <typename Scalar, int N>
nrplanar::Model<Scalar, N> make_model(const Chain& c) {
  Eigen::Matrix<double, N, 1> L(c.n), lc(c.n), m(c.n), I(c.n);
  for (int i = 0; i < c.n; ++i) {
    L(i) = c.L[i];
    lc(i) = c.lc[i];
    m(i) = c.m[i];
    I(i) = c.I[i];
  }
  const nrplanar::Model<double, N> model(L, lc, m, I, Eigen::Matrix<double, N, N>::Zero(c.n, c.n), 0.0, c.g0);
  return model.template cast<Scalar>();
}

// Each algorithm: name, the growth exponent its operation count should show, and run(model, data, q, qd, qdd, tau).
#define NRPLANAR_BENCH_ALGO(Struct, label, exponent, ...)                                                  \
  struct Struct {                                                                                         \
    static constexpr const char* name = label;                                                            \
    static constexpr double expected_exponent = exponent;                                                 \
    template <typename M, typename D, typename Q, typename QD, typename QDD, typename T>                  \
    static void run(const M& model, D& data, const Q& q, const QD& qd, const QDD& qdd, const T& tau) {    \
      (void)q; (void)qd; (void)qdd; (void)tau;                                                            \
      __VA_ARGS__;                                                                                        \
    }                                                                                                     \
  };

NRPLANAR_BENCH_ALGO(Kinmodel, "kinmodel", 2, nrplanar::kinmodel(model, data, q, qd))
NRPLANAR_BENCH_ALGO(Dynmodel, "dynmodel", 3, nrplanar::dynmodel(model, data, q, qd))
NRPLANAR_BENCH_ALGO(Rnea, "rnea", 1, nrplanar::rnea(model, data, q, qd, qdd))
NRPLANAR_BENCH_ALGO(Nle, "nonlinear_effects", 1, nrplanar::nonlinear_effects(model, data, q, qd))
NRPLANAR_BENCH_ALGO(Gravity, "gravity", 1, nrplanar::gravity(model, data, q))
NRPLANAR_BENCH_ALGO(Crba, "crba", 2, nrplanar::crba(model, data, q))
NRPLANAR_BENCH_ALGO(Aba, "aba", 1, nrplanar::aba(model, data, q, qd, tau))
NRPLANAR_BENCH_ALGO(FastKinematics, "fast_kinematics", 1, nrplanar::fast_kinematics(model, data, q, qd))
NRPLANAR_BENCH_ALGO(ForwardDynamics, "forward_dynamics", 3, nrplanar::forward_dynamics(model, data, q, qd, tau))
NRPLANAR_BENCH_ALGO(Coriolis, "coriolis_matrix", 2, nrplanar::coriolis_matrix(model, data, q, qd))
NRPLANAR_BENCH_ALGO(RneaDerivatives, "rnea_derivatives", 2, nrplanar::rnea_derivatives(model, data, q, qd, qdd))
NRPLANAR_BENCH_ALGO(AbaDerivatives, "aba_derivatives", 2, nrplanar::aba_derivatives(model, data, q, qd, tau))

/// The algorithms of this build, in table order.
using Algorithms = std::tuple<Kinmodel, Dynmodel, Rnea, Nle, Gravity, Crba, Aba, FastKinematics, ForwardDynamics,
                              Coriolis, RneaDerivatives, AbaDerivatives>;

/// Calls f.template operator()<Algo>() for every algorithm.
template <typename F, typename... A>
void for_each_algorithm(F&& f, std::tuple<A...>*) {
  (f(static_cast<A*>(nullptr)), ...);
}
template <typename F>
void for_each_algorithm(F&& f) {
  for_each_algorithm(f, static_cast<Algorithms*>(nullptr));
}

/// One call, kept out of line so the compiler cannot fold it into the benchmark loop (Pinocchio's timings.cpp
/// does the same).
template <typename Algo, typename M, typename D, typename Q, typename QD, typename QDD, typename T>
NRPLANAR_BENCH_NOINLINE void call(const M& model, D& data, const Q& q, const QD& qd, const QDD& qdd, const T& tau) {
  Algo::run(model, data, q, qd, qdd, tau);
}

}  // namespace bench
