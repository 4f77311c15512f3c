/// @file sincos.hpp
/// sin and cos of all the joint (or link) angles in one pass that the compiler vectorises: the only
/// trigonometry of the recursive algorithms, which with libm's sin and cos took half of their instructions.
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <type_traits>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// Angles up to this magnitude [rad] take the polynomial route; larger, infinite or NaN ones libm's sin and cos.
/// At |x| = 1e6 the two-part reduction below is still exact to 1e-20 (|k| < 2^20, k P1 exact).
constexpr double sincos_fast_limit = 1e6;

/// Whether the polynomial route may be taken: it rounds by adding and subtracting 1.5 2^52 and reduces by a
/// two-part subtraction, which -ffast-math may fold away (GCC, Clang: __FAST_MATH__, __ASSOCIATIVE_MATH__; MSVC
/// /fp:fast: _M_FP_FAST) and x87 excess precision (FLT_EVAL_METHOD != 0) would not round; there libm is used.
#if defined(__FAST_MATH__) || defined(__ASSOCIATIVE_MATH__) || defined(_M_FP_FAST) || FLT_EVAL_METHOD != 0
constexpr bool sincos_polynomial = false;
#else
constexpr bool sincos_polynomial = true;
#endif

/// The integer nearest to y (|y| < 2^51) as a double: adding 1.5 2^52 leaves no fraction bits, so the addition
/// rounds in the default round-to-nearest mode, and subtracting it again is exact. Two additions, no conversion.
inline double nearest_integer(double y) { return (y + 0x1.8p52) - 0x1.8p52; }

/// s[i] = sin x[i], c[i] = cos x[i] for i < n; returns how many of the x[i] are outside |x| <= sincos_fast_limit
/// (their s, c are then meaningless and the caller takes libm's).
///
/// Range reduction x = k pi/2 + r with |r| <= pi/4, k the integer nearest to x 2/pi, by Cody and Waite's
/// subtraction in two parts (pi/2 = P1 + P2 to 86 bits, P1 with 33 significant bits, so k P1 is exact); then the
/// Taylor series sin r = r - r^3/3! + ... + r^17/17! and cos r = 1 - r^2/2! + ... + r^16/16! (truncation errors at
/// pi/4: 8e-20 and 2e-18, below half an ulp), evaluated by Estrin's scheme (four multiply-adds deep instead of
/// eight); the quadrant k mod 4 swaps and negates them. All in double, without branches or integer conversions, so
/// GCC vectorises the loop at -O3 without any special flag (2 lanes with SSE2, 4 with AVX). Within 2 ulp of libm
/// (tests/cpp/test_sincos.cpp). W. J. Cody and W. Waite, Software Manual for the Elementary Functions, 1980, ch. 8.
inline double sincos_lanes(const double* x, double* s, double* c, int n) {
  constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
  constexpr double P1 = 0x1.921fb544p+0, P2 = 0x1.0b4611a626331p-34;
  // Taylor coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!
  constexpr double s1 = -1.0 / 6, s2 = 1.0 / 120, s3 = -1.0 / 5040, s4 = 1.0 / 362880, s5 = -1.0 / 39916800,
                   s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0, s8 = 1.0 / 355687428096000.0;
  constexpr double c2 = 1.0 / 24, c3 = -1.0 / 720, c4 = 1.0 / 40320, c5 = -1.0 / 3628800, c6 = 1.0 / 479001600,
                   c7 = -1.0 / 87178291200.0, c8 = 1.0 / 20922789888000.0;
  double slow = 0;  // a count in double, which GCC vectorises even with SSE2 only
  for (int i = 0; i < n; ++i) {
    const double kd = nearest_integer(x[i] * two_over_pi);
    const double q = kd - 4.0 * nearest_integer(0.25 * kd);  // k mod 4, as -2, -1, 0, 1 or 2
    const double r = (x[i] - kd * P1) - kd * P2;
    const double z = r * r, z2 = z * z, z4 = z2 * z2;
    const double ps = ((s1 + s2 * z) + z2 * (s3 + s4 * z)) + z4 * ((s5 + s6 * z) + z2 * (s7 + s8 * z));
    const double pc = ((c2 + c3 * z) + z2 * (c4 + c5 * z)) + z4 * ((c6 + c7 * z) + z2 * c8);
    const double sr = r + (r * z) * ps, cr = (1.0 - 0.5 * z) + z2 * pc;
    // x = k pi/2 + r: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr) for k mod 4 = 0, 1, 2, 3
    const bool odd = std::abs(q) == 1.0;
    const double a = odd ? cr : sr, b = odd ? sr : cr;
    slow += std::abs(x[i]) <= sincos_fast_limit ? 0.0 : 1.0;  // false for NaN too
    s[i] = (q < -0.5 || q > 1.5) ? -a : a;
    c[i] = (q > 0.5 || q < -1.5) ? -b : b;
  }
  return slow;
}

/// s = sin x, c = cos x coefficient-wise (dim n each), s and c plain contiguous vectors distinct from x. For
/// double one pass of sincos_lanes, and libm for angles beyond sincos_fast_limit; for every other Scalar (float,
/// AutoDiff, OpCounter), and under -ffast-math, std::sin and std::cos (or the type's own, found by
/// argument-dependent lookup).
template <typename Dx, typename Ds, typename Dc>
void sincos(const Eigen::MatrixBase<Dx>& x, Eigen::MatrixBase<Ds>& s, Eigen::MatrixBase<Dc>& c) {
  using Scalar = typename Ds::Scalar;
  using std::cos;
  using std::sin;
  const int n = static_cast<int>(x.size());
  if constexpr (sincos_polynomial && std::is_same_v<Scalar, double> && std::is_same_v<typename Dx::Scalar, double>) {
    double* const sp = s.derived().data();
    double* const cp = c.derived().data();
    const double* xp;
    if constexpr (bool(Eigen::internal::traits<Dx>::Flags & Eigen::DirectAccessBit) &&
                  Dx::InnerStrideAtCompileTime == 1) {
      xp = x.derived().data();
    } else {  // an expression: evaluated into s first (then the loop runs without vectors, correct all the same)
      s.derived() = x.derived();
      xp = sp;
    }
    const double slow = sincos_lanes(xp, sp, cp, n);
    if (slow == 0) return;
    for (int i = 0; i < n; ++i)  // NaN, infinite or huge angles: libm, which handles them all
      if (!(std::abs(x(i)) <= sincos_fast_limit)) {
        s(i) = std::sin(double(x(i)));
        c(i) = std::cos(double(x(i)));
      }
  } else {
    for (int i = 0; i < n; ++i) {
      s(i) = sin(x(i));
      c(i) = cos(x(i));
    }
  }
}

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
