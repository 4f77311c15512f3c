/// @file data.hpp
/// The mutable workspace and results of the algorithms, sized once from a Model (Pinocchio's Model/Data split).
#pragma once

#include <Eigen/Dense>

#include "model.hpp"

namespace nrplanar {

/// Workspace and results for one thread. Building it is the only step that allocates (dynamic N);
/// every algorithm afterwards writes into the members below and allocates nothing.
template <typename Scalar_, int N_ = Eigen::Dynamic>
struct Data {
  using Scalar = Scalar_;
  static constexpr int N = N_;
  static constexpr int N1 = (N == Eigen::Dynamic ? Eigen::Dynamic : N + 1);
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2N = Eigen::Matrix<Scalar, 2, N>;
  using Matrix2N1 = Eigen::Matrix<Scalar, 2, N1>;

  explicit Data(const Model<Scalar, N>& model)
      : n(model.n()),
        phi(Vector::Zero(n)),
        cphi(Vector::Zero(n)),
        sphi(Vector::Zero(n)),
        r(Matrix2N::Zero(2, n)),
        joints(Matrix2N1::Zero(2, n + 1)),
        x(Vector2::Zero()),
        J(Matrix2N::Zero(2, n)),
        Jd(Matrix2N::Zero(2, n)),
        com(Matrix2N::Zero(2, n)),
        H(Matrix::Zero(n, n)),
        h(Vector::Zero(n)),
        g(Vector::Zero(n)),
        JL(Matrix2N::Zero(2, n)),
        JLd(Matrix2N::Zero(2, n)) {}

  int n;  ///< number of joints

  // kinmodel (eqs. 2-6)
  Vector phi;        ///< absolute link angles phi_i = q_1 + ... + q_i [rad] (eq. 2) (dim n)
  Vector cphi;       ///< cos(phi_i) (dim n)
  Vector sphi;       ///< sin(phi_i) (dim n)
  Matrix2N r;        ///< the paper's partial results (x_i, y_i): tip relative to joint i [m] (eq. 3) (dim 2 x n)
  Matrix2N1 joints;  ///< base, joints 2..n and tip in the base frame [m]; column i-1 is joint i (dim 2 x (n+1))
  Vector2 x;         ///< tip position [m] (eq. 1)
  Matrix2N J;        ///< tip Jacobian dx/dq [m/rad] (eq. 5) (dim 2 x n)
  Matrix2N Jd;       ///< time derivative of J [m/(rad s)] (eq. 6) (dim 2 x n)

  // dynmodel (eqs. 7-15)
  Matrix2N com;  ///< centres of mass of the links in the base frame [m] (eq. 9) (dim 2 x n)
  Matrix H;      ///< joint-space inertia matrix [kg m^2] (eqs. 8, 11) (dim n x n)
  Vector h;      ///< Coriolis and centrifugal torques [N m] (eq. 12) (dim n)
  Vector g;      ///< gravity torques [N m] (eq. 15) (dim n)
  Matrix2N JL;   ///< workspace: linear Jacobian of one centre of mass (eq. 10) (dim 2 x n)
  Matrix2N JLd;  ///< workspace: its time derivative, sum_k dJL/dq_k qd_k (eqs. 13-14) (dim 2 x n)
};

/// True when `data` was built for a model of the same size.
template <typename Scalar, int N>
bool check(const Model<Scalar, N>& model, const Data<Scalar, N>& data) {
  return data.n == model.n() && data.H.rows() == model.n();
}

namespace detail {
/// Size checks shared by the algorithms: q-like arguments must have n entries.
template <typename Scalar, int N, typename D>
void check_joint_vector(const Model<Scalar, N>& model, const Data<Scalar, N>& data, const char* what,
                        const Eigen::MatrixBase<D>& v) {
  if (!check(model, data)) fail("data", "was built for a model with " + std::to_string(data.n) + " joints");
  if (v.cols() != 1) fail(what, "must be a column vector");
  check_size(what, v.size(), model.n());
}
}  // namespace detail

}  // namespace nrplanar
