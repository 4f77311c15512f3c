/// @file criteria/condition_number.hpp
/// The condition number sigma_max(J)/sigma_min(J) of the Jacobian and its analytic gradient.
#pragma once

#include <nrplanar/abi.hpp>

#include <limits>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of ConditionNumber (none).
struct ConditionNumberParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"condition_number", "ConditionNumber",
                                      "Condition number kappa = sigma_max(J)/sigma_min(J) >= 1 of the Jacobian: "
                                      "descend it (criterion_gain < 0) towards isotropic configurations."};
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() { return std::tuple<>(); }
};

/// \brief Condition number kappa = sigma_max(J)/sigma_min(J) = sqrt(lambda_max/lambda_min) of A = J J^T, >= 1.
///
/// For distinct eigenvalues d lambda = v^T dA v = 2 (J^T v).(dJ^T v) with v the unit eigenvector, so
/// dkappa = kappa/2 (dlambda_max/lambda_max - dlambda_min/lambda_min) = kappa <v_max v_max^T J/lambda_max -
/// v_min v_min^T J/lambda_min, dJ>. Where kappa = 1 (a repeated eigenvalue, the minimum of kappa) the gradient is 0,
/// the element of Clarke's generalised gradient at a minimum. At a singularity kappa is infinite: value() returns
/// +inf and gradient() throws SingularityError.
template <typename Scalar, int N = Eigen::Dynamic>
class ConditionNumber {
 public:
  /// Its parameters: none (ConditionNumberParams is empty, the kind's catalog entry only).
  using Params = ConditionNumberParams;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// Copies `model` and sizes the workspace for it, the only allocation (the parameters hold nothing).
  explicit ConditionNumber(const Model<Scalar, N>& model, const Params& = {})
      : model_(model), data_(model_, Storage::linear),
        zero_(Vector::Zero(model.n())), G_(Eigen::Matrix<Scalar, 2, N>::Zero(2, model.n())) {}

  /// kappa(q) >= 1, +inf at a singularity.
  Scalar value(const Vector& q) {
    using std::sqrt;
    fast_kinematics(model_, data_, q, zero_);
    A_ = data_.J * data_.J.transpose();
    detail::eig2(A_, lmin_, lmax_);
    if (!(value_of(lmin_) > 0)) return Scalar(std::numeric_limits<double>::infinity());
    return sqrt(lmax_ / lmin_);
  }
  /// Writes dkappa/dq (dim n) and returns kappa; throws SingularityError at a singularity.
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar kappa = value(q);
    if (!(value_of(lmin_) > 0))
      throw SingularityError("condition number", std::sqrt(std::max(value_of(lmin_), 0.0)),
                             std::sqrt(std::max(value_of(lmax_), 0.0)));
    if (!(value_of(lmax_) > value_of(lmin_))) {
      grad.setZero();
      return kappa;
    }
    const Eigen::Matrix<Scalar, 2, 1> vmax = detail::eigvec2(A_, lmax_), vmin = detail::eigvec2(A_, lmin_);
    const detail::Matrix2<Scalar> P = vmax * vmax.transpose() / lmax_ - vmin * vmin.transpose() / lmin_;
    G_.noalias() = P * data_.J;
    detail::contract_dJ(data_, G_, grad);
    grad *= kappa;
    return kappa;
  }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector zero_;
  Eigen::Matrix<Scalar, 2, N> G_;
  detail::Matrix2<Scalar> A_;
  Scalar lmin_{0}, lmax_{0};
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
