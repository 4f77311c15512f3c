/// @file control/common.hpp
/// Pieces shared by the controllers: the singularity error, m x m algebra in closed form (m <= 3), task-space gains.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../catalog.hpp"
#include "../crba.hpp"
#include "../kinematics.hpp"
#include "../rnea.hpp"
#include "../task/reference.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Thrown by a controller that needs (J J^T)^{-1} at a configuration where J loses rank.
class SingularityError : public std::runtime_error {
 public:
  /// `controller` names the controller in the message; sigma_min <= sigma_max are the singular values
  /// of the inverted task Jacobian (of J, or of J H^(-1/2) for an inertia-weighted inverse).
  SingularityError(const std::string& controller, double sigma_min, double sigma_max)
      : std::runtime_error(message(controller, sigma_min, sigma_max)), sigma_min_(sigma_min), sigma_max_(sigma_max) {}
  /// The smallest singular value of the inverted task Jacobian at the failing configuration.
  double sigma_min() const { return sigma_min_; }
  /// The largest singular value of the inverted task Jacobian at the failing configuration.
  double sigma_max() const { return sigma_max_; }

 private:
  static std::string message(const std::string& controller, double smin, double smax) {
    std::ostringstream os;
    os << controller << ": singular configuration, the Jacobian's singular values are " << smax << " and " << smin
       << " (ratio below the singularity tolerance); use the damped least-squares controller near singularities";
    return os.str();
  }
  double sigma_min_, sigma_max_;
};

namespace detail {

template <typename Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
/// The m x m matrices of a task of m rows (m = 1, 2, 3): fixed size, so the algebra below allocates nothing.
template <typename Scalar, int M>
using MatrixM = Eigen::Matrix<Scalar, M, M>;

/// Eigenvalues lmin <= lmax of a symmetric 2 x 2 matrix, in closed form.
template <typename Scalar>
void eig2(const Matrix2<Scalar>& A, Scalar& lmin, Scalar& lmax) {
  using std::sqrt;
  const Scalar m = (A(0, 0) + A(1, 1)) / Scalar(2);
  const Scalar d = (A(0, 0) - A(1, 1)) / Scalar(2);
  const Scalar r = sqrt(d * d + A(0, 1) * A(1, 0));
  lmin = m - r;
  lmax = m + r;
}

/// The smallest and largest eigenvalue of a symmetric m x m matrix (m = 1, 2, 3), in closed form; for m = 3 the
/// trigonometric solution of the characteristic cubic (Smith 1961): with q = tr(A)/3, p^2 = |A - q I|_F^2 / 6 and
/// r = det((A - q I)/p)/2, the eigenvalues are q + 2 p cos(acos(r)/3 + 2 pi k/3), k = 0, 1, 2.
template <typename Scalar, int M>
void sym_extremes(const MatrixM<Scalar, M>& A, Scalar& lmin, Scalar& lmax) {
  using std::acos;
  using std::cos;
  using std::sqrt;
  if constexpr (M == 1) {
    lmin = lmax = A(0, 0);
  } else if constexpr (M == 2) {
    eig2(A, lmin, lmax);
  } else {
    static_assert(M == 3, "tasks have 1, 2 or 3 rows");
    const Scalar q = A.trace() / Scalar(3);
    const Scalar off = A(0, 1) * A(0, 1) + A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2);
    const Scalar d0 = A(0, 0) - q, d1 = A(1, 1) - q, d2 = A(2, 2) - q;
    const Scalar p2 = (d0 * d0 + d1 * d1 + d2 * d2 + Scalar(2) * off) / Scalar(6);
    if (!(value_of(p2) > 0)) {  // a multiple of I
      lmin = lmax = q;
      return;
    }
    const Scalar p = sqrt(p2);
    const MatrixM<Scalar, 3> B = (A - q * MatrixM<Scalar, 3>::Identity()) / p;
    Scalar r = B.determinant() / Scalar(2);
    if (value_of(r) > 1) r = Scalar(1);
    if (value_of(r) < -1) r = Scalar(-1);
    const Scalar angle = acos(r) / Scalar(3), third = Scalar(2.0943951023931954923);  // 2 pi / 3
    lmax = q + Scalar(2) * p * cos(angle);
    lmin = q + Scalar(2) * p * cos(angle + third);
  }
}

/// Inverse of a 2 x 2 matrix by its adjugate; the caller has checked that it is regular.
template <typename Scalar>
Matrix2<Scalar> inverse2(const Matrix2<Scalar>& A) {
  const Scalar det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  Matrix2<Scalar> inv;
  inv << A(1, 1) / det, -A(0, 1) / det, -A(1, 0) / det, A(0, 0) / det;
  return inv;
}

/// Inverse of a regular m x m matrix (m = 1, 2, 3) in closed form (the adjugate over the determinant).
template <typename Scalar, int M>
MatrixM<Scalar, M> inverse_sym(const MatrixM<Scalar, M>& A) {
  if constexpr (M == 1) return MatrixM<Scalar, 1>::Constant(Scalar(1) / A(0, 0));
  else if constexpr (M == 2) return inverse2(A);
  else return A.inverse();  // Eigen's 3 x 3 inverse is the cofactor formula
}

/// Inverse of A = J J^T (or J H^-1 J^T; symmetric positive semidefinite m x m); throws SingularityError when
/// lambda_min(A) <= tol^2 lambda_max(A), i.e. sigma_min/sigma_max <= tol.
template <typename Scalar, int M>
MatrixM<Scalar, M> checked_inverse(const MatrixM<Scalar, M>& A, double tol, const char* controller) {
  Scalar lmin, lmax;
  sym_extremes(A, lmin, lmax);
  const double lo = value_of(lmin), hi = value_of(lmax);
  if (!(lo > tol * tol * hi))
    throw SingularityError(controller, std::sqrt(std::max(lo, 0.0)), std::sqrt(std::max(hi, 0.0)));
  return inverse_sym(A);
}

}  // namespace detail

/// Task-space gains of the closed loop e_dd + Kv e_d + Kp e = 0, the same for x and y (a field group of the
/// task-space controllers' parameters; Kv = 2 sqrt(Kp) is critical damping).
template <typename Scalar>
struct TaskGains {
  Scalar Kp = Scalar(100);  ///< [1/s^2]
  Scalar Kv = Scalar(20);   ///< [1/s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(Kp, "1/s^2", "task-space stiffness of the error dynamics e_dd + Kv e_d + Kp e = 0",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(Kv, "1/s", "task-space damping of the error dynamics (2 sqrt(Kp) is critical)",
                       catalog::nonnegative()));
  }
};

/// The smallest ratio sigma_min(J)/sigma_max(J) at which a controller still inverts J J^T (a field group).
struct SingularTolerance {
  /// The ratio sigma_min/sigma_max at or below which the controller throws SingularityError.
  double singular_tolerance = 1e-6;
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(singular_tolerance, "",
                                          "sigma_min(J)/sigma_max(J) below which the configuration counts as "
                                          "singular (SingularityError)",
                                          catalog::between(0.0, 1.0, true, true)));
  }
};

namespace detail {
/// The model terms of the task-space controllers by the recursive algorithms: x, J, Jd (fast_kinematics, O(n)),
/// H (crba, O(n^2)) and data.nle = h + B qd + g (nonlinear_effects, O(n)); the paper's dynmodel gives the same
/// in O(n^3).
template <typename Scalar, int N, typename Dq, typename Dqd>
void controller_terms(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
                      const Eigen::MatrixBase<Dqd>& qd) {
  fast_kinematics(model, data, q, qd);
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd);
}

/// The commanded task acceleration of eq. (16) minus the drift: xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd,
/// from data.x, data.J, data.Jd (controller_terms, fast_kinematics or kinmodel must have run).
template <typename Scalar, int N, typename Dqd>
Eigen::Matrix<Scalar, 2, 1> task_acceleration(const Data<Scalar, N>& data, const Eigen::MatrixBase<Dqd>& qd,
                                              const TaskReference<Scalar>& ref, const TaskGains<Scalar>& gains) {
  const Eigen::Matrix<Scalar, 2, 1> xd = data.J * qd;
  return ref.xdd + gains.Kv * (ref.xd - xd) + gains.Kp * (ref.x - data.x) - data.Jd * qd;
}

/// qdd += (I - Jp J) xi without forming the projector: xi is added and its task part J xi taken out again
/// through the task inverse Jp (n x m). The step shared by every null-space term of the controllers.
template <typename Scalar, int N, int M, typename DJ>
void add_null_space(Eigen::Matrix<Scalar, N, 1>& qdd, const Eigen::Matrix<Scalar, N, M>& Jp,
                    const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, N, 1>& xi) {
  const Eigen::Matrix<Scalar, M, 1> Jxi = J * xi;
  qdd += xi;
  qdd.noalias() -= Jp * Jxi;
}
}  // namespace detail

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
