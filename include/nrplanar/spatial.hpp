/// @file spatial.hpp
/// Planar spatial (Plücker) algebra shared by the recursive algorithms: motion vectors [omega, vx, vy],
/// force vectors [n, fx, fy], the joint transforms, the planar cross products and the link inertias.
///
/// Link frame i has its origin at joint i and its x axis along link i (absolute angle phi_i); frame -1 is the base.
/// Featherstone, Rigid Body Dynamics Algorithms (RBDA), ch. 2.15 (planar vectors) and the planar routines of
/// spatial_v2 (plnr, crmp, crfp, mcI).
#pragma once

#include <nrplanar/abi.hpp>

#include "data.hpp"
#include "sincos.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

/// The Plücker transform X_i from frame i-1 to frame i: a shift by d along the x axis of frame i-1 (d = l_{i-1},
/// 0 for joint 1) and then a rotation by q_i. As a matrix, X = [1 0 0; s d, c, s; c d, -s, c].
template <typename Scalar>
struct PlanarTransform {
  Scalar c, s, d;  ///< cos q_i, sin q_i, l_{i-1} [m]

  /// X m: a motion vector of frame i-1 expressed in frame i (5 mul, 3 add).
  Vector3<Scalar> apply(const Vector3<Scalar>& m) const {
    const Scalar y = m(2) + d * m(0);  // velocity of the new origin: v + omega z x (d, 0)
    return Vector3<Scalar>(m(0), c * m(1) + s * y, c * y - s * m(1));
  }

  /// X^T f: a force vector of frame i expressed in frame i-1 (5 mul, 3 add).
  Vector3<Scalar> apply_transpose(const Vector3<Scalar>& f) const {
    const Scalar fx = c * f(1) - s * f(2);
    const Scalar fy = s * f(1) + c * f(2);
    return Vector3<Scalar>(f(0) + d * fy, fx, fy);  // the moment moves to the old origin: n + (d, 0) x F
  }

  /// X^T A X for any 3 x 3 A (an inertia of frame i seen from frame i-1): X^T applied to the columns, then the rows.
  Matrix3<Scalar> congruence(const Matrix3<Scalar>& A) const {
    Matrix3<Scalar> B;
    for (int k = 0; k < 3; ++k) B.col(k) = apply_transpose(A.col(k));
    Matrix3<Scalar> C;
    for (int k = 0; k < 3; ++k) C.row(k) = apply_transpose(B.row(k).transpose()).transpose();
    return C;
  }

  /// The 2 x 2 block Xs^T [a b; b e] Xs of a congruence, Xs = [c s; -s c] the rotating part of X: its entries
  /// (1,1), (1,2), (2,2). Written with the products of c and s, which do not depend on a, b, e, so that each entry
  /// is two or three multiply-adds after its inputs: the recursions of crba and aba run through here (18 flops).
  void rotate_block(const Scalar& a, const Scalar& b, const Scalar& e, Scalar& m11, Scalar& m12, Scalar& m22) const {
    const Scalar cc = c * c, ss = s * s, cs = c * s;
    const Scalar p = cs * (b + b);  // 2 c s b
    m11 = cc * a + ss * e - p;
    m22 = ss * a + cc * e + p;
    m12 = cs * (a - e) + (cc - ss) * b;
  }

  /// X^T A X for a symmetric A (a composite inertia): the 2 x 2 block turns by q (rotate_block), then the shift by d
  /// fills the first row, (X^T A X)_00 = A_00 + 2 d r_2 + d^2 m_22 with r = X^T-rotated first row (34 flops
  /// instead of the 48 of congruence()).
  Matrix3<Scalar> congruence_symmetric(const Matrix3<Scalar>& A) const {
    Scalar m11, m12, m22;
    rotate_block(A(1, 1), A(2, 1), A(2, 2), m11, m12, m22);
    const Scalar r1 = c * A(0, 1) - s * A(0, 2), r2 = s * A(0, 1) + c * A(0, 2);
    const Scalar m00 = (A(0, 0) + (d + d) * r2) + (d * d) * m22, m01 = r1 + d * m12, m02 = r2 + d * m22;
    Matrix3<Scalar> C;
    C << m00, m01, m02, m01, m11, m12, m02, m12, m22;
    return C;
  }

  /// X^T A X for A = [0 0 0; 0 a b; 0 b e], the shape of an articulated inertia once its own joint axis is
  /// projected out (aba): the 2 x 2 block turns by q (rotate_block), then the shift by d fills the first row and
  /// column. 22 flops instead of the 48 of congruence().
  Matrix3<Scalar> congruence_projected(const Scalar& a, const Scalar& b, const Scalar& e) const {
    Scalar m11, m12, m22;
    rotate_block(a, b, e, m11, m12, m22);
    const Scalar dm12 = d * m12, dm22 = d * m22;
    Matrix3<Scalar> C;
    C << (d * d) * m22, dm12, dm22, dm12, m11, m12, dm22, m12, m22;
    return C;
  }
};

/// X_i of joint i from the cached data.cq, data.sq (see update_joint_sincos).
template <typename Scalar, int N>
PlanarTransform<Scalar> joint_transform(const Model<Scalar, N>& model, const Data<Scalar, N>& data, int i) {
  return PlanarTransform<Scalar>{data.cq(i), data.sq(i), i > 0 ? model.L()(i - 1) : Scalar(0)};
}

/// data.cq, data.sq = cos q, sin q: the only trigonometry of the recursive algorithms (n sin, n cos), in one
/// vectorised pass for double (sincos.hpp).
template <typename Scalar, int N, typename Dq>
void update_joint_sincos(Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q) {
  sincos(q, data.sq, data.cq);
}

/// v x S for the joint axis S = [1, 0, 0] (crm(v) S): the velocity-product term of a revolute joint.
template <typename Scalar>
Vector3<Scalar> cross_axis(const Vector3<Scalar>& v) {
  return Vector3<Scalar>(Scalar(0), v(2), -v(1));
}

/// S x* f = crf(S) f for S = [1, 0, 0]: how a force vector turns with the joint.
template <typename Scalar>
Vector3<Scalar> axis_cross_force(const Vector3<Scalar>& f) {
  return Vector3<Scalar>(Scalar(0), -f(2), f(1));
}

/// v x* f = crf(v) f, the planar force cross product (crfp).
template <typename Scalar>
Vector3<Scalar> cross_force(const Vector3<Scalar>& v, const Vector3<Scalar>& f) {
  return Vector3<Scalar>(v(1) * f(2) - v(2) * f(1), -v(0) * f(2), v(0) * f(1));
}

/// crm(v) = [0 0 0; vy 0 -omega; -vx omega 0], the planar motion cross-product matrix (crmp).
template <typename Scalar>
Matrix3<Scalar> crm_matrix(const Vector3<Scalar>& v) {
  Matrix3<Scalar> X = Matrix3<Scalar>::Zero();
  X(1, 0) = v(2);
  X(1, 2) = -v(0);
  X(2, 0) = -v(1);
  X(2, 1) = v(0);
  return X;
}

/// The inertia of one link about its joint, in its own frame: mass m, first moment h = m c_x and rotational
/// inertia J about the joint; the centre of mass lies on the link axis, so c_y = 0 and
/// I = [J 0 h; 0 m 0; h 0 m] (mcI with c = (l_c, 0)).
template <typename Scalar>
struct LinkInertia {
  Scalar m, h, J;  ///< [kg], [kg m], [kg m^2]

  /// I v: the momentum of a motion v (5 mul, 2 add).
  Vector3<Scalar> operator*(const Vector3<Scalar>& v) const {
    return Vector3<Scalar>(J * v(0) + h * v(2), m * v(1), h * v(0) + m * v(2));
  }

  /// v x* I v, the velocity-product (bias) force of a link moving at v = [omega, vx, vy]: with I v =
  /// [J omega + h vy, m vx, h omega + m vy] the cross product collapses to [h omega vx, -omega (h omega + m vy),
  /// m omega vx] (6 mul, 1 add instead of the 9 mul, 3 add of cross_force(v, I * v)).
  Vector3<Scalar> bias_force(const Vector3<Scalar>& v) const {
    const Scalar hw = h * v(0);
    return Vector3<Scalar>(hw * v(1), -v(0) * (hw + m * v(2)), v(0) * (m * v(1)));
  }

  /// I a + v x* I v: the net force on a link with acceleration a and velocity v, the Newton-Euler equation of
  /// RBDA eq. (5.9) (11 mul, 6 add instead of 14 mul, 8 add).
  Vector3<Scalar> net_force(const Vector3<Scalar>& v, const Vector3<Scalar>& a) const {
    const Scalar hw = h * v(0);
    return Vector3<Scalar>(J * a(0) + h * a(2) + hw * v(1), m * a(1) - v(0) * (hw + m * v(2)),
                           h * a(0) + m * a(2) + v(0) * (m * v(1)));
  }

  Matrix3<Scalar> matrix() const {
    Matrix3<Scalar> I = Matrix3<Scalar>::Zero();
    I(0, 0) = J;
    I(0, 2) = I(2, 0) = h;
    I(1, 1) = I(2, 2) = m;
    return I;
  }

  /// A += I, touching only the four non-zero entries.
  template <typename D>
  void add_to(Eigen::MatrixBase<D>& A) const {
    A(0, 0) += J;
    A(0, 2) += h;
    A(2, 0) += h;
    A(1, 1) += m;
    A(2, 2) += m;
  }
};

/// The inertia of link i; the tip load m_load is a point mass at (l_n, 0) of the last link, so it joins that link.
template <typename Scalar, int N>
LinkInertia<Scalar> link_inertia(const Model<Scalar, N>& model, int i) {
  const Scalar& m = model.m()(i);
  const Scalar& lc = model.Lc()(i);
  const Scalar h = m * lc;
  LinkInertia<Scalar> I{m, h, model.I()(i) + h * lc};  // J = I_c + m l_c^2 about the joint (parallel axes)
  if (i == model.n() - 1) {
    const Scalar& ml = model.m_load();
    const Scalar& l = model.L()(i);
    I.m += ml;
    I.h += ml * l;
    I.J += ml * l * l;
  }
  return I;
}

/// out += B qd with plain loops, skipping what the structure of B (Model::friction) leaves out; works for every
/// Scalar and never allocates (0, n or n^2 mul-adds).
template <typename Scalar, int N, typename Dqd, typename Dout>
void add_friction(const Model<Scalar, N>& model, const Eigen::MatrixBase<Dqd>& qd, Eigen::MatrixBase<Dout>& out) {
  const int n = model.n();
  switch (model.friction()) {
    case Friction::none:
      return;
    case Friction::diagonal:
      for (int i = 0; i < n; ++i) out(i) += model.B()(i, i) * qd(i);
      return;
    case Friction::full:
      for (int i = 0; i < n; ++i) {
        Scalar s(0);
        for (int j = 0; j < n; ++j) s += model.B()(i, j) * qd(j);
        out(i) += s;
      }
  }
}

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
