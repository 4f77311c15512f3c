/// @file sim/vector_ops.hpp
/// The vector operations CVODES spends its own time in, compiled in the caller's translation unit for the short
/// state vectors of an arm (2n numbers, n of a few to a few hundred).
///
/// CVODES does its arithmetic through the N_Vector's table of operations. The serial library's entries are
/// general (special cases, helper calls, no inlining across the library boundary) and, for a 10-number state, cost
/// about 280 instructions per linear sum; the Adams predictor alone makes q (q + 1) / 2 of them per step. These
/// loops replace the hot entries of a serial vector's table (its clones, CVODES's history and work vectors, inherit
/// them) and keep the serial layout, so that the dense linear solver and N_VGetArrayPointer work as before.
#pragma once

#include <nrplanar/abi.hpp>

#include <algorithm>
#include <cmath>

#include <nvector/nvector_serial.h>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {
namespace detail {

/// z = a x + b y (N_VLinearSum).
inline void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

/// z = c x (N_VScale).
inline void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

/// sqrt(sum_i (x_i w_i)^2 / n), the weighted root-mean-square norm of CVODES's error tests (N_VWrmsNorm).
inline sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  sunrealtype sum = 0;
  for (sunindextype i = 0; i < n; ++i) sum += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return std::sqrt(sum / static_cast<sunrealtype>(n));
}

/// The length of one block of the augmented state [y, s_1 .. s_p] of the integration under way on this thread (0:
/// none), for block_wrms_norm: CVODE's vector operations carry no data of their caller, and a vector's table is
/// copied into its clones, so the integrator sets it for the duration of its CVode call (NormBlocks).
inline thread_local sunindextype norm_block = 0;

/// Sets norm_block for a scope and restores the previous value (a right-hand side may run an integration itself).
class NormBlocks {
 public:
  explicit NormBlocks(sunindextype block) : previous_(norm_block) { norm_block = block; }
  ~NormBlocks() { norm_block = previous_; }
  NormBlocks(const NormBlocks&) = delete;
  NormBlocks& operator=(const NormBlocks&) = delete;

 private:
  sunindextype previous_;
};

/// The largest wrms_norm of the blocks of norm_block entries (the whole vector when none is set): the error test
/// and the corrector's convergence test of the augmented state hold for y and for every s_j on its own, as
/// CVODES's test of the state and its sensitivities (cvSensNorm), instead of for their mean.
inline sunrealtype block_wrms_norm(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x), b = norm_block > 0 && n % norm_block == 0 ? norm_block : n;
  const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  sunrealtype largest = 0;
  for (sunindextype start = 0; start < n; start += b) {
    sunrealtype sum = 0;
    for (sunindextype i = start; i < start + b; ++i) sum += (xd[i] * wd[i]) * (xd[i] * wd[i]);
    largest = std::max(largest, sum);
  }
  return std::sqrt(largest / static_cast<sunrealtype>(b));
}

/// z = sum_k c_k X_k (N_VLinearCombination; z may be X_0): the predictor's and the interpolation's sums.
inline int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) {
    sunrealtype s = c[0] * NV_DATA_S(X[0])[i];
    for (int k = 1; k < nvec; ++k) s += c[k] * NV_DATA_S(X[k])[i];
    zd[i] = s;
  }
  return 0;
}

/// Z_k = a_k x + Y_k for k < nvec (N_VScaleAddMulti; Z_k may be Y_k).
inline int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  for (int k = 0; k < nvec; ++k) {
    const sunrealtype *yd = NV_DATA_S(Y[k]);
    sunrealtype* zd = NV_DATA_S(Z[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

/// z = c (N_VConst), z = |x| (N_VAbs), z = 1 / x (N_VInv), z = x + b (N_VAddConst): the error weights of every
/// step, 1 / (rtol |y| + atol).
inline void constant(sunrealtype c, N_Vector z) {
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(z); ++i) zd[i] = c;
}
inline void absolute(N_Vector x, N_Vector z) {  ///< see constant()
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(x); ++i) zd[i] = std::abs(xd[i]);
}
inline void inverse(N_Vector x, N_Vector z) {  ///< see constant()
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(x); ++i) zd[i] = 1 / xd[i];
}
inline void add_constant(N_Vector x, sunrealtype b, N_Vector z) {  ///< see constant()
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(x); ++i) zd[i] = xd[i] + b;
}

/// Puts the operations above into the table of the serial vector v; the vectors cloned from it inherit them.
/// `blocks`: v is an augmented state, whose norm is block_wrms_norm.
inline void use_inline_ops(N_Vector v, bool blocks = false) {
  v->ops->nvconst = constant;
  v->ops->nvabs = absolute;
  v->ops->nvinv = inverse;
  v->ops->nvaddconst = add_constant;
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvwrmsnorm = blocks ? block_wrms_norm : wrms_norm;
  v->ops->nvlinearcombination = linear_combination;
  v->ops->nvscaleaddmulti = scale_add_multi;
}

}  // namespace detail
}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
