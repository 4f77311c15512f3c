/// @file world/joint_torques.hpp
/// The joint torques that a force on a point of the arm produces, tau = J_p^T F (issue 13, part 3).
#pragma once

#include <nrplanar/abi.hpp>

#include <limits>
#include <string>

#include "../kinematics.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// A point fixed on the centre line of a link: link `link` (0..n-1; -1 the last), `along` [m] from its joint
/// (not given, NaN: the link's end, so the default point is the tip).
template <typename Scalar>
struct ArmPoint {
  /// The link, 0..n-1; -1: the last link.
  int link = -1;
  /// The distance from the link's joint along its centre line [m]; NaN (the default): the link's end.
  Scalar along = Scalar(std::numeric_limits<double>::quiet_NaN());
};

/// \brief tau = J_p(q)^T F: the joint torques [N m] that the force F [N], applied at the point `point` of the arm,
/// produces; tau_j = (p - p_j) x F for the joints j <= link that move the point, 0 beyond (J_p(:, j) = e_z x (p - p_j)).
///
/// With F the force the environment applies to the arm, the arm at rest balances g(q) = tau + J_p^T F.
/// \param model the arm (n joints); \param data workspace (its positions are updated); \param q [rad] (dim n)
/// \param F force [N]; \param point where it acts (ArmPoint{} is the tip); \param tau_out output [N m] (dim n)
/// \return tau. \throws ParameterError naming "point" for a link outside -1..n-1, or "q"/"tau" for wrong sizes.
template <typename Scalar, int N, typename Dq, typename DF, typename Dt>
const Dt& joint_torques(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
                        const Eigen::MatrixBase<DF>& F, const ArmPoint<Scalar>& point,
                        const Eigen::MatrixBase<Dt>& tau_out) {
  auto& tau = const_cast<Eigen::MatrixBase<Dt>&>(tau_out);
  using Vector2 = typename Data<Scalar, N>::Vector2;
  const int n = model.n();
  const int k = point.link < 0 ? n - 1 : point.link;
  if (point.link < -1 || point.link >= n)
    detail::fail("point", "link must be in [-1, " + std::to_string(n - 1) + "], got " + std::to_string(point.link));
  detail::check_size("F", F.size(), 2);
  detail::check_size("tau", tau.size(), n);
  fast_kinematics(model, data, q, Data<Scalar, N>::Vector::Zero(n));
  const Scalar along = std::isnan(value_of(point.along)) ? model.L()(k) : point.along;
  const Vector2 p = data.joints.col(k) + along * Vector2(data.cphi(k), data.sphi(k));
  for (int j = 0; j < n; ++j)
    tau(j) = j <= k ? Scalar((p(0) - data.joints(0, j)) * F(1) - (p(1) - data.joints(1, j)) * F(0)) : Scalar(0);
  return tau.derived();
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
