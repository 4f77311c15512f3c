/// @file energy.hpp
/// Kinetic, potential and total energy, the total centre of mass and its Jacobian, each O(n).
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// Absolute angles, joint and centre-of-mass positions: data.phi, cphi, sphi, joints (2 x (n+1)), com, x.
template <typename Scalar, int N, typename Dq>
void update_positions(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q) {
  Scalar phi(0);
  for (int i = 0; i < model.n(); ++i) data.phi(i) = phi += q(i);
  sincos(data.phi, data.sphi, data.cphi);
  data.joints.col(0).setZero();
  for (int i = 0; i < model.n(); ++i) {
    const typename Data<Scalar, N>::Vector2 e(data.cphi(i), data.sphi(i));
    data.joints.col(i + 1) = data.joints.col(i) + model.L()(i) * e;
    data.com.col(i) = data.joints.col(i) + model.Lc()(i) * e;
  }
  data.x = data.joints.col(model.n());
}

/// The mass of the links and the load; refuses a massless arm, whose centre of mass does not exist.
template <typename Scalar, int N>
Scalar total_mass(const Model<Scalar, N>& model) {
  const Scalar M = model.m().sum() + model.m_load();
  if (!(value_of(M) > 0)) fail("model", "the total mass is zero, so there is no centre of mass");
  return M;
}
}  // namespace detail

/// \brief Kinetic energy T = 1/2 qd^T H(q) qd = sum_i 1/2 v_i^T I_i v_i, O(n).
///
/// One pass of link velocities v_i = X_i v_{i-1} + S qd_i in planar spatial vectors; the load is part of link n.
/// \param q  joint angles [rad] (dim n)
/// \param qd joint velocities [rad/s] (dim n)
/// \return data.kinetic_energy [J]
/// \note Equal to 1/2 qd^T crba(q) qd. Featherstone, RBDA, ch. 2.13 (kinetic energy of a rigid body).
template <typename Scalar, int N, typename Dq, typename Dqd>
const Scalar& kinetic_energy(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
                             const Eigen::MatrixBase<Dqd>& qd) {
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  detail::update_joint_sincos(data, q);
  detail::Vector3<Scalar> v = detail::Vector3<Scalar>::Zero();
  Scalar T(0);
  for (int i = 0; i < model.n(); ++i) {
    v = detail::joint_transform(model, data, i).apply(v);
    v(0) += qd(i);
    data.v.col(i) = v;
    T += v.dot(detail::link_inertia(model, i) * v);
  }
  data.kinetic_energy = Scalar(0.5) * T;
  return data.kinetic_energy;
}

/// \brief Potential energy V = g0 (sum_i m_i y_ci + m_load y_tip), zero at the height of the base, O(n).
/// \param q joint angles [rad] (dim n)
/// \return data.potential_energy [J]; also the positions data.joints, data.com, data.x.
/// \note gravity(q) = dV/dq. Featherstone, RBDA, ch. 5.
template <typename Scalar, int N, typename Dq>
const Scalar& potential_energy(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q) {
  detail::check_joint_vector(model, data, "q", q);
  detail::update_positions(model, data, q);
  Scalar V = model.m_load() * data.x(1);
  for (int i = 0; i < model.n(); ++i) V += model.m()(i) * data.com(1, i);
  data.potential_energy = model.g0() * V;
  return data.potential_energy;
}

/// \brief Total mechanical energy E = T + V.
/// \param q  joint angles [rad] (dim n)
/// \param qd joint velocities [rad/s] (dim n)
/// \return data.mechanical_energy [J]; also data.kinetic_energy and data.potential_energy.
/// \note dE/dt = qd^T (tau - B qd) along the motion of tau = H qdd + h + B qd + g (the power balance).
template <typename Scalar, int N, typename Dq, typename Dqd>
const Scalar& energy(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
                     const Eigen::MatrixBase<Dqd>& qd) {
  data.mechanical_energy = kinetic_energy(model, data, q, qd) + potential_energy(model, data, q);
  return data.mechanical_energy;
}

/// \brief The centre of mass of all links and the load, (sum_i m_i c_i + m_load x) / M, O(n).
/// \param q joint angles [rad] (dim n)
/// \return data.com_total [m] (dim 2); also data.joints, data.com, data.x.
/// \throws std::invalid_argument when the total mass M is zero.
/// \note potential_energy = g0 M com_total(1).
template <typename Scalar, int N, typename Dq>
const typename Data<Scalar, N>::Vector2& center_of_mass(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                        const Eigen::MatrixBase<Dq>& q) {
  detail::check_joint_vector(model, data, "q", q);
  const Scalar M = detail::total_mass(model);
  detail::update_positions(model, data, q);
  data.com_total = model.m_load() * data.x;
  for (int i = 0; i < model.n(); ++i) data.com_total += model.m()(i) * data.com.col(i);
  data.com_total /= M;
  return data.com_total;
}

/// \brief The Jacobian of the total centre of mass, J_com = d com_total / dq, O(n).
///
/// Joint j turns the links j..n and the load about p_j, so with their mass M_j and first moment s_j,
/// J_com(:, j) = z x (s_j - M_j p_j) / M, where z x (a, b) = (-b, a); s_j and M_j are summed from the tip down.
/// \param q joint angles [rad] (dim n)
/// \return data.Jcom [m/rad] (dim 2 x n); also data.com_total and the positions of center_of_mass.
/// \throws std::invalid_argument when the total mass M is zero.
/// \note gravity(q) = g0 M J_com(1, :)^T. Featherstone, RBDA, ch. 4.
template <typename Scalar, int N, typename Dq>
const typename Data<Scalar, N>::Matrix2N& jacobian_com(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                       const Eigen::MatrixBase<Dq>& q) {
  detail::check_joint_vector(model, data, "q", q);
  const Scalar M = detail::total_mass(model);
  detail::update_positions(model, data, q);
  typename Data<Scalar, N>::Vector2 s = model.m_load() * data.x;
  Scalar Mj = model.m_load();
  for (int j = model.n() - 1; j >= 0; --j) {
    s += model.m()(j) * data.com.col(j);
    Mj += model.m()(j);
    data.Jcom(0, j) = (Mj * data.joints(1, j) - s(1)) / M;
    data.Jcom(1, j) = (s(0) - Mj * data.joints(0, j)) / M;
  }
  data.com_total = s / M;
  return data.Jcom;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
