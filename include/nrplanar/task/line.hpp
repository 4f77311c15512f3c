/// @file task/line.hpp
/// A straight line from x0 to x1 with quintic timing: rest to rest, zero acceleration at both ends.
#pragma once

#include <stdexcept>
#include <string>

#include "../scalar.hpp"
#include "reference.hpp"

namespace nrplanar {

/// x_r(t) = x0 + s((t - t0)/T) (x1 - x0) with the quintic blend s; x0 before t0, x1 after t0 + T.
template <typename Scalar>
class LineTask {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// \param x0 start [m]; \param x1 end [m]; \param T duration [s] > 0; \param t0 start time [s]
  LineTask(const Vector2& x0, const Vector2& x1, const Scalar& T, const Scalar& t0 = Scalar(0))
      : x0_(x0), x1_(x1), T_(T), t0_(t0) {
    if (!(value_of(T) > 0)) detail::fail("T", "the duration of the line must be > 0, got " + std::to_string(value_of(T)));
  }

  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    Scalar tau = (t - t0_) / T_;
    if (value_of(tau) < 0) tau = Scalar(0);
    if (value_of(tau) > 1) tau = Scalar(1);
    Scalar s, sd, sdd;
    detail::quintic_blend(tau, s, sd, sdd);
    const bool moving = value_of(t) > value_of(t0_) && value_of(t) < value_of(t0_ + T_);
    ref.x = x0_ + s * (x1_ - x0_);
    if (moving) {
      ref.xd = (sd / T_) * (x1_ - x0_);
      ref.xdd = (sdd / (T_ * T_)) * (x1_ - x0_);
    } else {
      ref.xd.setZero();
      ref.xdd.setZero();
    }
  }
  /// End time of the motion [s].
  Scalar duration() const { return t0_ + T_; }

 private:
  Vector2 x0_, x1_;
  Scalar T_, t0_;
};

}  // namespace nrplanar
