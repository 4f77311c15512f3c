/// @file criteria/joint_limit_distance.hpp
/// Liegeois' distance from the joint limits and its gradient.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of JointLimitDistance.
template <typename Scalar, int N = Eigen::Dynamic>
struct JointLimitDistanceParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"joint_limit_distance", "JointLimitDistance",
                                      "Liegeois' distance from the joint limits, 1/(2n) sum ((q - mid)/(q_max - "
                                      "q_min))^2: 0 in the middle of every range; descend it (criterion_gain < 0)."};
  Eigen::Matrix<Scalar, N, 1> q_min = catalog::unset<Eigen::Matrix<Scalar, N, 1>>();  ///< [rad]
  Eigen::Matrix<Scalar, N, 1> q_max = catalog::unset<Eigen::Matrix<Scalar, N, 1>>();  ///< [rad]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(q_min, "rad", "lower joint limits", catalog::any(), catalog::required),
                           NRPLANAR_FIELD(q_max, "rad", "upper joint limits, each above its q_min", catalog::any(),
                                          catalog::required));
  }
  /// The rule between the fields: q_max[i] > q_min[i] for every joint i.
  void check(long /*n*/) const {
    for (Eigen::Index i = 0; i < q_min.size(); ++i)
      if (!(value_of(q_max(i)) > value_of(q_min(i))))
        throw ParameterError("q_max", "q_max[" + std::to_string(i) + "]: must exceed q_min[" + std::to_string(i) +
                                          "] = " + detail::num(value_of(q_min(i))) + ", got " +
                                          detail::num(value_of(q_max(i))), i);
  }
};

/// \brief Distance from the joint limits (Liegeois 1977): w = 1/(2n) sum_i ((q_i - qbar_i)/(qmax_i - qmin_i))^2,
/// qbar the middle of the range; 0 in the middle of every range, larger towards the limits, so a null-space term
/// descends it (negative gain). dw/dq_i = (q_i - qbar_i) / (n (qmax_i - qmin_i)^2).
template <typename Scalar, int N = Eigen::Dynamic>
class JointLimitDistance {
 public:
  /// Its parameters: the joint limits q_min, q_max.
  using Params = JointLimitDistanceParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// \throws ParameterError naming the limit that fails its check (sizes, q_max > q_min).
  JointLimitDistance(const Model<Scalar, N>& model, const Params& params)
      : mid_(((catalog::check(params, model.n()), params.q_min) + params.q_max) / Scalar(2)),
        range_(params.q_max - params.q_min) {}
  /// w(q) >= 0 (dimensionless).
  Scalar value(const Vector& q) const {
    detail::check_size("q", q.size(), mid_.size());
    return (q - mid_).cwiseQuotient(range_).squaredNorm() / Scalar(2 * mid_.size());
  }
  /// Writes dw/dq [1/rad] (dim n) and returns w.
  Scalar gradient(const Vector& q, Vector& grad) const {
    grad = (q - mid_).cwiseQuotient(range_.cwiseProduct(range_)) / Scalar(mid_.size());
    return value(q);
  }

 private:
  Vector mid_, range_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
