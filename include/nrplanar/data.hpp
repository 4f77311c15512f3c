/// @file data.hpp
/// The mutable workspace and results of the algorithms, sized once from a Model (Pinocchio's Model/Data split).
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Dense>

#include "model.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// The number of per-joint terms rnea_derivatives keeps in Data::Dw (detail::DerivativeTerm in derivatives.hpp).
inline constexpr int derivative_terms = 24;
}  // namespace detail

/// What a Data holds (dynamic N): every member (`full`, the default), or only those that grow like n (`linear`):
/// the n x n matrices (H, Hchol, C, the derivative matrices, Minv, Wsolve) are then empty. A linear Data serves
/// the kinematics, rnea, aba, nonlinear_effects, energy and point kinematics, which is all a closed loop under an
/// O(n) controller needs; a hyper-redundant arm of 1000 joints then needs 0.8 MB per Data instead of 89 MB. The
/// algorithms that fill an n x n matrix (dynmodel, crba, forward_dynamics, coriolis_matrix, the derivatives) throw
/// ParameterError naming `data` when given a linear one. With a fixed N every member is inline and both are full.
enum class Storage { full, linear };

/// Workspace and results for one thread. Building it is the only step that allocates (dynamic N);
/// every algorithm afterwards writes into the members below and allocates nothing.
template <typename Scalar_, int N_ = Eigen::Dynamic>
struct Data {
  using Scalar = Scalar_;                    ///< the scalar of every quantity
  static constexpr int N = N_;               ///< the number of joints, or Eigen::Dynamic
  static constexpr int N1 = (N == Eigen::Dynamic ? Eigen::Dynamic : N + 1);  ///< n + 1 (joints and the tip)
  using Vector = Eigen::Matrix<Scalar, N, 1>;       ///< (dim n)
  using Matrix = Eigen::Matrix<Scalar, N, N>;       ///< (dim n x n)
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;      ///< a planar point or vector
  using Matrix2N = Eigen::Matrix<Scalar, 2, N>;     ///< (dim 2 x n), e.g. a Jacobian
  using Matrix2N1 = Eigen::Matrix<Scalar, 2, N1>;   ///< (dim 2 x (n + 1)), e.g. the joint positions and the tip

  /// Every quantity sized for `model` (and zero): the workspace of all algorithms, allocated here only.
  /// `storage` = Storage::linear leaves the n x n matrices empty (dynamic N): O(n) memory, see Storage.
  explicit Data(const Model<Scalar, N>& model, Storage storage = Storage::full)
      : n(model.n()),
        n_matrix(N != Eigen::Dynamic || storage == Storage::full ? n : 0),
        phi(Vector::Zero(n)),
        cphi(Vector::Zero(n)),
        sphi(Vector::Zero(n)),
        r(Matrix2N::Zero(2, n)),
        joints(Matrix2N1::Zero(2, n + 1)),
        x(Vector2::Zero()),
        J(Matrix2N::Zero(2, n)),
        Jd(Matrix2N::Zero(2, n)),
        com(Matrix2N::Zero(2, n)),
        H(Matrix::Zero(n_matrix, n_matrix)),
        h(Vector::Zero(n)),
        g(Vector::Zero(n)),
        JL(Matrix2N::Zero(2, n)),
        JLd(Matrix2N::Zero(2, n)) {}

  int n;         ///< number of joints
  int n_matrix;  ///< the size of the n x n matrices: n, or 0 in a linear Data (Storage::linear)

  /// True when the n x n matrices are there (not a linear Data): what crba and the derivatives need.
  bool full() const { return n_matrix == n; }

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

  // ---------------------------------------------------------------------------------------------------------------
  // Recursive algorithms (rnea, crba, aba, forward_dynamics, coriolis, kinematics, energy, derivatives).
  // Planar spatial vectors are columns [omega, vx, vy] (motion) or [n, fx, fy] (force) in the frame of their link
  // (origin at the joint, x along the link). Sized from n, which is initialised first, so no constructor edits.
  static constexpr int N3 = (N == Eigen::Dynamic ? Eigen::Dynamic : 3 * N);  ///< 3 n
  using Matrix3N = Eigen::Matrix<Scalar, 3, N>;     ///< n planar spatial vectors, one column each
  using Matrix33N = Eigen::Matrix<Scalar, 3, N3>;   ///< n 3 x 3 spatial matrices side by side

  Vector cq = Vector::Zero(n);          ///< cos q_i of the joint angles (dim n)
  Vector sq = Vector::Zero(n);          ///< sin q_i (dim n)
  Matrix3N v = Matrix3N::Zero(3, n);    ///< link velocities [rad/s, m/s] (dim 3 x n)
  Matrix3N a = Matrix3N::Zero(3, n);    ///< link accelerations, gravity included as a base acceleration g0 along +y
                                        ///< [rad/s^2, m/s^2] (dim 3 x n)
  Matrix3N f = Matrix3N::Zero(3, n);    ///< rnea: force across joint i onto link i [N m, N] (dim 3 x n)
  Matrix3N c = Matrix3N::Zero(3, n);    ///< aba: velocity-product accelerations [rad/s^2, m/s^2] (dim 3 x n)
  Matrix3N pA = Matrix3N::Zero(3, n);   ///< aba: articulated bias forces [N m, N] (dim 3 x n)
  Matrix33N IA = Matrix33N::Zero(3, 3 * n);  ///< aba: articulated inertias, block i = cols 3i..3i+2 (dim 3 x 3n)
  Vector u = Vector::Zero(n);           ///< aba: tau - B qd - bias, per joint [N m] (dim n)
  Matrix3N UD = Matrix3N::Zero(3, n);   ///< aba: U_i(1) / D_i, U_i(2) / D_i [m, 1/m] and u_i / D_i [rad/s^2] with
                                        ///< U_i = IA_i S, D_i = S^T U_i, per joint (dim 3 x n)
  Eigen::Matrix<Scalar, N, 2> Fxy = Eigen::Matrix<Scalar, N, 2>::Zero(n, 2);  ///< crba: the force parts of
                                        ///< Ic_i S walked down the chain, link i in row i [N] (dim n x 2)
  Matrix2N1 joints_vel = Matrix2N1::Zero(2, n + 1);  ///< velocities of the columns of data.joints [m/s] (dim 2 x (n+1))

  Vector tau = Vector::Zero(n);         ///< rnea: joint torques H qdd + h + B qd + g [N m] (dim n)
  Vector nle = Vector::Zero(n);         ///< nonlinear_effects: h + B qd + g [N m] (dim n)
  Vector qdd = Vector::Zero(n);         ///< aba, forward_dynamics: joint accelerations [rad/s^2] (dim n)
  /// forward_dynamics: Cholesky factor L of H = L L^T, lower triangle (dim n x n)
  Matrix Hchol = Matrix::Zero(n_matrix, n_matrix);
  /// coriolis_matrix: C qd = h, Hdot - 2 C skew [kg m^2/s] (dim n x n)
  Matrix C = Matrix::Zero(n_matrix, n_matrix);
  Vector2 Jdqd = Vector2::Zero();       ///< fast_kinematics: Jd qd, the tip acceleration at qdd = 0 [m/s^2]
  Vector2 com_total = Vector2::Zero();  ///< center_of_mass: centre of mass of links and load [m]
  Matrix2N Jcom = Matrix2N::Zero(2, n); ///< jacobian_com: d com_total / dq [m/rad] (dim 2 x n)
  Scalar kinetic_energy = Scalar(0);    ///< [J]
  Scalar potential_energy = Scalar(0);  ///< g0 times the heights of the masses above the base [J]
  Scalar mechanical_energy = Scalar(0); ///< kinetic + potential [J]
  Matrix dtau_dq = Matrix::Zero(n_matrix, n_matrix);  ///< rnea_derivatives: d tau / dq [N m/rad] (dim n x n)
  Matrix dtau_dqd = Matrix::Zero(n_matrix, n_matrix);  ///< rnea_derivatives: d tau / dqd [N m s/rad] (dim n x n)
  Matrix dqdd_dq = Matrix::Zero(n_matrix, n_matrix);  ///< aba_derivatives: d qdd / dq [1/s^2] (dim n x n)
  Matrix dqdd_dqd = Matrix::Zero(n_matrix, n_matrix);  ///< aba_derivatives: d qdd / dqd [1/s] (dim n x n)
  Matrix Minv = Matrix::Zero(n_matrix, n_matrix);  ///< aba_derivatives: d qdd / dtau = H^-1 [1/(kg m^2)] (dim n x n)
  Eigen::Matrix<Scalar, N, detail::derivative_terms> Dw =
      Eigen::Matrix<Scalar, N, detail::derivative_terms>::Zero(n, detail::derivative_terms);  ///< rnea_derivatives:
                                        ///< per-joint terms in the base frame, detail::DerivativeTerm (dim n x 24)
  /// aba_derivatives: the right-hand sides [-dtau/dq, -dtau/dqd, I] and their solutions, row-major (dim n x 3n)
  Eigen::Matrix<Scalar, N, N3, Eigen::RowMajor> Wsolve =
      Eigen::Matrix<Scalar, N, N3, Eigen::RowMajor>::Zero(n_matrix, 3 * n_matrix);
  Eigen::Matrix<Scalar, N3, 3> Psolve = Eigen::Matrix<Scalar, N3, 3>::Zero(3 * n, 3);  ///< aba_derivatives: the
                                        ///< bias forces, then accelerations, of every right-hand side (dim 3n x 3)
};

/// True when `data` was built for a model of the same size.
template <typename Scalar, int N>
bool check(const Model<Scalar, N>& model, const Data<Scalar, N>& data) {
  return data.n == model.n() && data.cq.rows() == model.n();
}

namespace detail {
/// The error of check_joint_vector, out of line so that the check itself inlines into every algorithm.
[[noreturn]] inline void fail_joint_vector(int data_n, int model_n, const char* what, long rows, long cols) {
  if (data_n != model_n) fail("data", "was built for a model with " + std::to_string(data_n) + " joints");
  if (cols != 1) fail(what, "must be a column vector");
  check_size(what, rows, model_n);
  fail(what, "does not fit the model");  // unreachable: one of the above failed
}

/// The check of the algorithms that fill an n x n matrix: `data` must be full (not Storage::linear).
template <typename Scalar, int N>
void require_full(const Data<Scalar, N>& data, const char* algorithm) {
  if (!data.full())
    fail("data", std::string("was built with Storage::linear, without the n x n matrices that ") + algorithm +
                     " fills; build it with Data(model)");
}

/// Size checks shared by the algorithms: q-like arguments must have n entries.
template <typename Scalar, int N, typename D>
void check_joint_vector(const Model<Scalar, N>& model, const Data<Scalar, N>& data, const char* what,
                        const Eigen::MatrixBase<D>& v) {
  if (!check(model, data) || v.cols() != 1 || v.rows() != model.n())
    fail_joint_vector(data.n, model.n(), what, static_cast<long>(v.rows()), static_cast<long>(v.cols()));
}
}  // namespace detail

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
