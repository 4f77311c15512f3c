/// @file point_kinematics.hpp
/// Kinematics of any point of the arm (a joint, a point on link k, the tip) and of the orientation of the last link:
/// position, Jacobian (m x n, m = 2 or 3), its time derivative and Jd qd, in O(n) from fast_kinematics' results.
#pragma once

#include <nrplanar/abi.hpp>

#include <string>

#include "kinematics.hpp"
#include "task/reference.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief The kinematics of one point of the arm and, when asked, of phi_n = q_1 + ... + q_n (the absolute angle of
/// the last link): the rows of a task of m = 2 (x, y) or m = 3 (x, y, phi). A workspace sized once from the model;
/// point_kinematics() writes into it and allocates nothing. Rows 0..m-1 of every member hold the result.
template <typename Scalar, int N = Eigen::Dynamic>
struct PointKinematics {
  /// A task-space vector: x, y [m] and phi_n [rad], or their rates (dim 3).
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  /// Task rows over the joints: x, y and phi_n (dim 3 x n).
  using Matrix3N = Eigen::Matrix<Scalar, 3, N>;

  /// Sizes J and Jd for `model` (3 x n, zero), the only allocation.
  explicit PointKinematics(const Model<Scalar, N>& model)
      : J(Matrix3N::Zero(3, model.n())), Jd(Matrix3N::Zero(3, model.n())) {}

  int m = 2;                       ///< rows of the task: 2 (the point) or 3 (the point and phi_n)
  int link = -1;                   ///< the link the point is on, 0..n-1 (the tip: n-1)
  Scalar along = Scalar(0);        ///< its distance from joint `link` along that link [m] (the tip: L_{n-1})
  Vector3 x = Vector3::Zero();     ///< position [m] (rows 0, 1) and phi_n [rad] (row 2)
  Vector3 xd = Vector3::Zero();    ///< velocity J qd [m/s, rad/s]
  Vector3 Jdqd = Vector3::Zero();  ///< Jd qd, the acceleration at qdd = 0 [m/s^2]; 0 in row 2
  Matrix3N J;                      ///< Jacobian [m/rad] (rows 0, 1; 0 beyond column link), ones in row 2 (dim 3 x n)
  Matrix3N Jd;                     ///< its time derivative [m/(rad s)]; row 2 is 0 (dim 3 x n)
};

/// \brief The point at distance `along` from joint `link` on link `link` (the tip for link = -1) and, with
/// `orientation`, phi_n: position, velocity, Jacobian, its derivative and Jd qd at the state of the last
/// fast_kinematics(model, data, q, qd) call.
///
/// p = p_k + a e_k with e_k = (cos phi_k, sin phi_k) and p_k joint k (data.joints); the links after k do not move
/// it, so J(:, j) = z x (p - p_j) for j <= k and 0 beyond (paper eqs. 4-5 for any point), and
/// Jd(:, j) = z x (pd - pd_j) with pd = pd_k + a phid_k z x e_k; Jd qd = -sum_{i<k} phid_i^2 r_i - phid_k^2 a e_k
/// (r_i = L_i e_i, phid_i = qd_1 + ... + qd_i), the centripetal acceleration of the chain up to the point.
/// phi_n's row is dphi_n/dq = (1, ..., 1), with Jd = 0.
/// \param model the arm (n joints); \param data after fast_kinematics(model, data, q, qd)
/// \param qd the joint velocities [rad/s] given to that call (dim n)
/// \param link 0..n-1, or -1 for the tip; \param along [m] >= 0 (ignored for the tip)
/// \param orientation true: also phi_n (m = 3); \param out workspace built for model
/// \return out (see PointKinematics). \throws ParameterError naming link or along when out of range.
/// \note The tip (link = -1) gives data.x, data.J, data.Jd and data.Jdqd bit for bit. O(n).
template <typename Scalar, int N, typename Dqd>
const PointKinematics<Scalar, N>& point_kinematics(const Model<Scalar, N>& model, const Data<Scalar, N>& data,
                                                   const Eigen::MatrixBase<Dqd>& qd, int link, const Scalar& along,
                                                   bool orientation, PointKinematics<Scalar, N>& out) {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const int n = model.n();
  detail::check_joint_vector(model, data, "qd", qd);
  if (out.J.cols() != n)
    detail::fail("out", "was built for a model with " + std::to_string(out.J.cols()) + " joints, not " +
                            std::to_string(n));
  if (link < -1 || link >= n)
    detail::fail("link", "must be -1 (the tip) or a link 0.." + std::to_string(n - 1) + ", got " + std::to_string(link));
  if (link >= 0 && !(value_of(along) >= 0 && std::isfinite(value_of(along))))
    detail::fail("along", "must be >= 0 and finite, got " + detail::num(value_of(along)));
  const int k = link < 0 ? n - 1 : link;
  const Scalar a = link < 0 ? model.L()(n - 1) : along;
  out.m = orientation ? 3 : 2;
  out.link = k;
  out.along = a;
  const Vector2 e(data.cphi(k), data.sphi(k));
  Scalar phid(0);
  Vector2 acc = Vector2::Zero();
  for (int i = 0; i < k; ++i) {  // the centripetal terms of the links before the point, as fast_kinematics adds them
    phid += qd(i);
    acc -= (phid * phid) * Vector2(model.L()(i) * Vector2(data.cphi(i), data.sphi(i)));
  }
  phid += qd(k);
  const Vector2 ra = a * e;
  acc -= (phid * phid) * ra;
  const Vector2 p = data.joints.col(k) + ra;
  const Vector2 pd = data.joints_vel.col(k) + phid * Vector2(-ra(1), ra(0));
  for (int j = 0; j <= k; ++j) {
    out.J(0, j) = -(p(1) - data.joints(1, j));
    out.J(1, j) = p(0) - data.joints(0, j);
    out.Jd(0, j) = data.joints_vel(1, j) - pd(1);
    out.Jd(1, j) = pd(0) - data.joints_vel(0, j);
  }
  out.J.topRightCorner(2, n - 1 - k).setZero();
  out.Jd.topRightCorner(2, n - 1 - k).setZero();
  out.x.template head<2>() = p;
  out.xd.template head<2>() = pd;
  out.Jdqd.template head<2>() = acc;
  out.J.row(2).setOnes();
  out.Jd.row(2).setZero();
  out.x(2) = data.phi(n - 1);
  out.xd(2) = qd.sum();
  out.Jdqd(2) = Scalar(0);
  return out;
}

/// \brief The point and orientation a task reference names (ref.link, ref.along, ref.orientation); see above.
template <typename Scalar, int N, typename Dqd>
const PointKinematics<Scalar, N>& point_kinematics(const Model<Scalar, N>& model, const Data<Scalar, N>& data,
                                                   const Eigen::MatrixBase<Dqd>& qd, const TaskReference<Scalar>& ref,
                                                   PointKinematics<Scalar, N>& out) {
  return point_kinematics(model, data, qd, ref.link, ref.along, ref.orientation, out);
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
