/// @file criteria/manipulability.hpp
/// Yoshikawa's manipulability sqrt(det(J J^T)) and its analytic gradient.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of Manipulability (none).
struct ManipulabilityParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"manipulability", "Manipulability",
                                      "Yoshikawa's manipulability w = sqrt(det(J J^T)) [m^2/rad^2]: climb it "
                                      "(criterion_gain > 0) to keep away from singularities."};
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() { return std::tuple<>(); }
};

/// \brief Yoshikawa's manipulability w = sqrt(det(J J^T)) and its gradient.
///
/// dw/dq_k = (w/2) tr((J J^T)^{-1} dA_k) with dA_k = dJ_k J^T + J dJ_k^T, that is <adj(J J^T) J, dJ_k> / w with
/// dJ_k from eq. (6): O(n^2) for the whole gradient. The adjugate keeps it finite near singularities; at a
/// singularity itself (w = 0, the minimum of w >= 0, where w is not differentiable) the gradient is 0, the element
/// of Clarke's generalised gradient at a minimum.
template <typename Scalar, int N = Eigen::Dynamic>
class Manipulability {
 public:
  /// Its parameters: none (ManipulabilityParams is empty, the kind's catalog entry only).
  using Params = ManipulabilityParams;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// Copies `model` and sizes the workspace for it, the only allocation (the parameters hold nothing).
  explicit Manipulability(const Model<Scalar, N>& model, const Params& = {})
      : model_(model), data_(model_, Storage::linear),
        zero_(Vector::Zero(model.n())), G_(Eigen::Matrix<Scalar, 2, N>::Zero(2, model.n())) {}

  /// w(q) [m^2/rad^2].
  Scalar value(const Vector& q) {
    fast_kinematics(model_, data_, q, zero_);
    A_ = data_.J * data_.J.transpose();
    return detail::sqrt_det_psd2(A_);
  }
  /// Writes dw/dq (dim n) and returns w.
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar w = value(q);
    if (!(value_of(w) > 0)) {
      grad.setZero();
      return w;
    }
    G_.noalias() = detail::adjugate2(A_) * data_.J;
    detail::contract_dJ(data_, G_, grad);
    grad /= w;
    return w;
  }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector zero_;
  Eigen::Matrix<Scalar, 2, N> G_;
  detail::Matrix2<Scalar> A_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
