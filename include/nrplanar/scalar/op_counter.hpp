/// @file scalar/op_counter.hpp
/// An operation-counting scalar: a double that counts every +, -, *, /, unary minus, comparison and each
/// elementary function (sqrt, sin, cos, ...) applied to it, so the exact operation count of any nrplanar
/// template can be measured by running it on OpCounter instead of double. Not part of the umbrella header.
///
/// \code
///   nrplanar::OpCounts::reset();
///   nrplanar::kinmodel(model_c, data_c, q_c, qd_c);   // model_c = model.cast<nrplanar::OpCounter>()
///   const nrplanar::OpCounts ops = nrplanar::OpCounts::snapshot();
///   ops.flops();  // + - * / ; ops.sin, ops.cos, ... separately
/// \endcode
///
/// The counters are thread-local: each thread counts its own operations. Constructing, copying and assigning
/// an OpCounter, and reading its value, count nothing.
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Operation counts of the current thread (see OpCounter).
struct OpCounts {
  std::uint64_t add = 0;  ///< a + b, a += b
  std::uint64_t sub = 0;  ///< a - b, a -= b
  std::uint64_t mul = 0;  ///< a * b, a *= b
  std::uint64_t div = 0;  ///< a / b, a /= b
  std::uint64_t neg = 0;  ///< -a (a sign flip; not part of flops())
  std::uint64_t cmp = 0;  ///< ==, !=, <, <=, >, >= (not part of flops())
  ///@{
  /// Elementary function calls, one counter per function (abs and fabs share abs).
  std::uint64_t sqrt = 0, sin = 0, cos = 0, tan = 0, asin = 0, acos = 0, atan = 0, atan2 = 0;
  std::uint64_t exp = 0, log = 0, pow = 0, abs = 0, hypot = 0, minmax = 0, floor_ceil = 0, fmod = 0;
  ///@}

  /// The floating-point operations +, -, *, / (what the paper's "No. of FPO" counts for arithmetic).
  std::uint64_t flops() const { return add + sub + mul + div; }
  /// Elementary functions: sqrt, trigonometric, exp, log, pow, hypot.
  std::uint64_t functions() const {
    return sqrt + sin + cos + tan + asin + acos + atan + atan2 + exp + log + pow + hypot;
  }
  /// flops() + functions(), each function call counted as one operation.
  std::uint64_t total() const { return flops() + functions(); }

  /// The counters of the calling thread (the ones OpCounter increments).
  static OpCounts& current() {
    static thread_local OpCounts counts;
    return counts;
  }
  /// Sets the calling thread's counters to zero.
  static void reset() { current() = OpCounts(); }
  /// A copy of the calling thread's counters.
  static OpCounts snapshot() { return current(); }

  ///@{
  /// Differences, equality and printing of counts.
  friend OpCounts operator-(OpCounts a, const OpCounts& b) {
    a.add -= b.add; a.sub -= b.sub; a.mul -= b.mul; a.div -= b.div; a.neg -= b.neg; a.cmp -= b.cmp;
    a.sqrt -= b.sqrt; a.sin -= b.sin; a.cos -= b.cos; a.tan -= b.tan; a.asin -= b.asin; a.acos -= b.acos;
    a.atan -= b.atan; a.atan2 -= b.atan2; a.exp -= b.exp; a.log -= b.log; a.pow -= b.pow; a.abs -= b.abs;
    a.hypot -= b.hypot; a.minmax -= b.minmax; a.floor_ceil -= b.floor_ceil; a.fmod -= b.fmod;
    return a;
  }
  friend bool operator==(const OpCounts& a, const OpCounts& b) {
    const OpCounts d1 = a - b, d2 = b - a;
    auto zero = [](const OpCounts& d) {
      return d.add == 0 && d.sub == 0 && d.mul == 0 && d.div == 0 && d.neg == 0 && d.cmp == 0 && d.sqrt == 0 &&
             d.sin == 0 && d.cos == 0 && d.tan == 0 && d.asin == 0 && d.acos == 0 && d.atan == 0 && d.atan2 == 0 &&
             d.exp == 0 && d.log == 0 && d.pow == 0 && d.abs == 0 && d.hypot == 0 && d.minmax == 0 &&
             d.floor_ceil == 0 && d.fmod == 0;
    };
    return zero(d1) && zero(d2);
  }
  friend bool operator!=(const OpCounts& a, const OpCounts& b) { return !(a == b); }
  friend std::ostream& operator<<(std::ostream& os, const OpCounts& c) {
    os << "{add " << c.add << ", sub " << c.sub << ", mul " << c.mul << ", div " << c.div << ", neg " << c.neg
       << ", cmp " << c.cmp << ", sqrt " << c.sqrt << ", sin " << c.sin << ", cos " << c.cos;
    if (c.tan) os << ", tan " << c.tan;
    if (c.asin) os << ", asin " << c.asin;
    if (c.acos) os << ", acos " << c.acos;
    if (c.atan) os << ", atan " << c.atan;
    if (c.atan2) os << ", atan2 " << c.atan2;
    if (c.exp) os << ", exp " << c.exp;
    if (c.log) os << ", log " << c.log;
    if (c.pow) os << ", pow " << c.pow;
    if (c.abs) os << ", abs " << c.abs;
    if (c.hypot) os << ", hypot " << c.hypot;
    if (c.minmax) os << ", min/max " << c.minmax;
    if (c.floor_ceil) os << ", floor/ceil " << c.floor_ceil;
    if (c.fmod) os << ", fmod " << c.fmod;
    return os << "; flops " << c.flops() << "}";
  }
  ///@}
};

/// A double that counts the operations applied to it in OpCounts::current(). Usable as an Eigen scalar
/// (Eigen::NumTraits is specialised below) and in every nrplanar template; the math functions are found by
/// ADL, so `using std::sin; sin(x)` calls the counting version.
class OpCounter {
 public:
  constexpr OpCounter() = default;  ///< zero
  ///@{
  /// Implicit from arithmetic types, so `Scalar(0)`, `x * 2.0` and Eigen's literals work. Counts nothing.
  constexpr OpCounter(double v) : v_(v) {}  // NOLINT(google-explicit-constructor)
  constexpr OpCounter(float v) : v_(v) {}   // NOLINT
  constexpr OpCounter(int v) : v_(v) {}     // NOLINT
  constexpr OpCounter(long v) : v_(static_cast<double>(v)) {}            // NOLINT
  constexpr OpCounter(long long v) : v_(static_cast<double>(v)) {}       // NOLINT
  constexpr OpCounter(unsigned v) : v_(v) {}                             // NOLINT
  constexpr OpCounter(unsigned long v) : v_(static_cast<double>(v)) {}   // NOLINT
  ///@}

  /// The plain value (nrplanar::value_of finds it); counts nothing.
  constexpr double value() const { return v_; }
  ///@{
  /// Explicit conversions to plain numbers; count nothing.
  explicit constexpr operator double() const { return v_; }
  explicit constexpr operator float() const { return static_cast<float>(v_); }
  explicit constexpr operator int() const { return static_cast<int>(v_); }
  explicit constexpr operator long() const { return static_cast<long>(v_); }
  ///@}

  ///@{
  /// Compound assignment: one add, sub, mul or div each.
  OpCounter& operator+=(const OpCounter& b) { ++c().add; v_ += b.v_; return *this; }
  OpCounter& operator-=(const OpCounter& b) { ++c().sub; v_ -= b.v_; return *this; }
  OpCounter& operator*=(const OpCounter& b) { ++c().mul; v_ *= b.v_; return *this; }
  OpCounter& operator/=(const OpCounter& b) { ++c().div; v_ /= b.v_; return *this; }
  ///@}

  ///@{
  /// Arithmetic: one add, sub, mul, div or neg each (unary plus counts nothing).
  friend OpCounter operator+(const OpCounter& a, const OpCounter& b) { ++c().add; return OpCounter(a.v_ + b.v_); }
  friend OpCounter operator-(const OpCounter& a, const OpCounter& b) { ++c().sub; return OpCounter(a.v_ - b.v_); }
  friend OpCounter operator*(const OpCounter& a, const OpCounter& b) { ++c().mul; return OpCounter(a.v_ * b.v_); }
  friend OpCounter operator/(const OpCounter& a, const OpCounter& b) { ++c().div; return OpCounter(a.v_ / b.v_); }
  friend OpCounter operator-(const OpCounter& a) { ++c().neg; return OpCounter(-a.v_); }
  friend OpCounter operator+(const OpCounter& a) { return a; }
  ///@}

  ///@{
  /// Comparisons: one cmp each.
  friend bool operator==(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ == b.v_; }
  friend bool operator!=(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ != b.v_; }
  friend bool operator<(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ < b.v_; }
  friend bool operator<=(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ <= b.v_; }
  friend bool operator>(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ > b.v_; }
  friend bool operator>=(const OpCounter& a, const OpCounter& b) { ++c().cmp; return a.v_ >= b.v_; }
  ///@}

  ///@{
  /// Elementary functions, found by argument-dependent lookup: one count of their kind each (isfinite,
  /// isnan, isinf and the stream output count nothing).
  // Elementary functions, found by argument-dependent lookup.
  friend OpCounter sqrt(const OpCounter& a) { ++c().sqrt; return OpCounter(std::sqrt(a.v_)); }
  friend OpCounter sin(const OpCounter& a) { ++c().sin; return OpCounter(std::sin(a.v_)); }
  friend OpCounter cos(const OpCounter& a) { ++c().cos; return OpCounter(std::cos(a.v_)); }
  friend OpCounter tan(const OpCounter& a) { ++c().tan; return OpCounter(std::tan(a.v_)); }
  friend OpCounter asin(const OpCounter& a) { ++c().asin; return OpCounter(std::asin(a.v_)); }
  friend OpCounter acos(const OpCounter& a) { ++c().acos; return OpCounter(std::acos(a.v_)); }
  friend OpCounter atan(const OpCounter& a) { ++c().atan; return OpCounter(std::atan(a.v_)); }
  friend OpCounter atan2(const OpCounter& y, const OpCounter& x) {
    ++c().atan2;
    return OpCounter(std::atan2(y.v_, x.v_));
  }
  friend OpCounter exp(const OpCounter& a) { ++c().exp; return OpCounter(std::exp(a.v_)); }
  friend OpCounter log(const OpCounter& a) { ++c().log; return OpCounter(std::log(a.v_)); }
  friend OpCounter pow(const OpCounter& a, const OpCounter& b) { ++c().pow; return OpCounter(std::pow(a.v_, b.v_)); }
  friend OpCounter hypot(const OpCounter& a, const OpCounter& b) {
    ++c().hypot;
    return OpCounter(std::hypot(a.v_, b.v_));
  }
  friend OpCounter abs(const OpCounter& a) { ++c().abs; return OpCounter(std::abs(a.v_)); }
  friend OpCounter fabs(const OpCounter& a) { ++c().abs; return OpCounter(std::abs(a.v_)); }
  friend OpCounter floor(const OpCounter& a) { ++c().floor_ceil; return OpCounter(std::floor(a.v_)); }
  friend OpCounter ceil(const OpCounter& a) { ++c().floor_ceil; return OpCounter(std::ceil(a.v_)); }
  friend OpCounter fmod(const OpCounter& a, const OpCounter& b) { ++c().fmod; return OpCounter(std::fmod(a.v_, b.v_)); }
  friend OpCounter min(const OpCounter& a, const OpCounter& b) { ++c().minmax; return a.v_ < b.v_ ? a : b; }
  friend OpCounter max(const OpCounter& a, const OpCounter& b) { ++c().minmax; return a.v_ < b.v_ ? b : a; }
  friend OpCounter fmin(const OpCounter& a, const OpCounter& b) { return min(a, b); }
  friend OpCounter fmax(const OpCounter& a, const OpCounter& b) { return max(a, b); }
  // Classification counts nothing.
  friend bool isfinite(const OpCounter& a) { return std::isfinite(a.v_); }
  friend bool isnan(const OpCounter& a) { return std::isnan(a.v_); }
  friend bool isinf(const OpCounter& a) { return std::isinf(a.v_); }

  friend std::ostream& operator<<(std::ostream& os, const OpCounter& a) { return os << a.v_; }
  ///@}

 private:
  static OpCounts& c() { return OpCounts::current(); }
  double v_ = 0.0;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar

namespace Eigen {
/// OpCounter is a real, signed, non-integer scalar; every operation costs one in Eigen's cost model.
template <>
struct NumTraits<nrplanar::OpCounter> : GenericNumTraits<nrplanar::OpCounter> {
  ///@{
  /// Eigen's scalar types: all OpCounter.
  using Real = nrplanar::OpCounter;
  using NonInteger = nrplanar::OpCounter;
  using Nested = nrplanar::OpCounter;
  using Literal = nrplanar::OpCounter;
  ///@}
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  ///@{
  /// The limits of double, as OpCounter.
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static inline Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
  static inline int digits() { return std::numeric_limits<double>::digits; }
  ///@}
};
}  // namespace Eigen
