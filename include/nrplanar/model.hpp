/// @file model.hpp
/// The immutable parameters of an n-R planar arm (paper section 2): link lengths, centres of mass,
/// masses, inertias, viscous friction, a point load at the tip and gravity.
#pragma once

#include <Eigen/Dense>
#include <sstream>
#include <string>

#include "scalar.hpp"

namespace nrplanar {

/// Parameters of an n-R planar manipulator moving in the vertical x-y plane, gravity along -y.
///
/// Joint i turns link i about z; the absolute angle of link i is phi_i = q_1 + ... + q_i (eq. 2).
/// Immutable after construction, so one Model can be shared by many threads, each with its own Data.
/// \tparam Scalar double, float, Eigen::AutoDiffScalar, or any type that behaves like a real number.
/// \tparam N      number of joints at compile time, or Eigen::Dynamic.
/// How the viscous friction matrix is structured, found once at construction so that the O(n) algorithms stay
/// O(n): no friction costs nothing, a diagonal B costs n multiply-adds, a full B n^2.
enum class Friction { none, diagonal, full };

template <typename Scalar_, int N_ = Eigen::Dynamic>
class Model {
 public:
  using Scalar = Scalar_;
  static constexpr int N = N_;
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using Matrix = Eigen::Matrix<Scalar, N, N>;  ///< (dim n x n)

  /// \param L  link lengths l_i > 0 [m] (dim n)
  /// \param Lc distances l_c,i from joint i to the centre of mass of link i [m] (dim n)
  /// \param m  link masses m_i >= 0 [kg] (dim n)
  /// \param I  moments of inertia about the centres of mass I_i >= 0 [kg m^2] (dim n)
  /// \param B  viscous friction matrix, symmetric positive semidefinite [N m s/rad] (dim n x n)
  /// \param m_load point mass at the tip >= 0 [kg]
  /// \param g0 gravitational acceleration along -y [m/s^2]; 0 gives a horizontal plane
  /// \throws std::invalid_argument naming the parameter and the index of the first bad value.
  template <typename DL, typename DLc, typename Dm, typename DI, typename DB>
  Model(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc, const Eigen::MatrixBase<Dm>& m,
        const Eigen::MatrixBase<DI>& I, const Eigen::MatrixBase<DB>& B, const Scalar& m_load = Scalar(0),
        const Scalar& g0 = Scalar(9.81)) {
    init(L, Lc, m, I, B, m_load, g0);
  }

  /// The same without friction (B = 0).
  template <typename DL, typename DLc, typename Dm, typename DI>
  Model(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc, const Eigen::MatrixBase<Dm>& m,
        const Eigen::MatrixBase<DI>& I) {
    init(L, Lc, m, I, Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(L.size(), L.size()), Scalar(0),
         Scalar(9.81));
  }

  /// n identical slender rods: length `length`, mass `mass`, centre of mass at mid-length,
  /// I = mass length^2 / 12 (Featherstone's planar(n) uses the same links with length 1, mass 1).
  static Model uniform(int n = (N == Eigen::Dynamic ? 3 : N), const Scalar& length = Scalar(1),
                       const Scalar& mass = Scalar(1), const Scalar& friction = Scalar(0),
                       const Scalar& m_load = Scalar(0), const Scalar& g0 = Scalar(9.81)) {
    if (n < 1 || (N != Eigen::Dynamic && n != N)) detail::fail("n", "must be >= 1 and match N, got " + std::to_string(n));
    Vector L = Vector::Constant(n, length);
    Vector m = Vector::Constant(n, mass);
    return Model(L, L / Scalar(2), m, m * length * length / Scalar(12), friction * Matrix::Identity(n, n), m_load, g0);
  }

  int n() const { return static_cast<int>(L_.size()); }
  const Vector& L() const { return L_; }
  const Vector& Lc() const { return Lc_; }
  const Vector& m() const { return m_; }
  const Vector& I() const { return I_; }
  const Matrix& B() const { return B_; }
  const Scalar& m_load() const { return m_load_; }
  const Scalar& g0() const { return g0_; }
  /// The structure of B: entries that are exactly zero at construction are skipped by the algorithms.
  Friction friction() const { return friction_; }

  /// The same model on another scalar type (for AutoDiff, float, operation counting).
  template <typename NewScalar>
  Model<NewScalar, N> cast() const {
    return Model<NewScalar, N>(L_.template cast<NewScalar>(), Lc_.template cast<NewScalar>(),
                               m_.template cast<NewScalar>(), I_.template cast<NewScalar>(),
                               B_.template cast<NewScalar>(), NewScalar(m_load_), NewScalar(g0_));
  }

 private:
  template <typename DL, typename DLc, typename Dm, typename DI, typename DB>
  void init(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc, const Eigen::MatrixBase<Dm>& m,
            const Eigen::MatrixBase<DI>& I, const Eigen::MatrixBase<DB>& B, const Scalar& m_load,
            const Scalar& g0) {
    const long n = L.size();
    if (L.cols() != 1 || n < 1) detail::fail("L", "must be a vector with at least one entry");
    if (N != Eigen::Dynamic) detail::check_size("L", n, N);
    detail::check_size("Lc", Lc.size(), n);
    detail::check_size("m", m.size(), n);
    detail::check_size("I", I.size(), n);
    if (B.rows() != n || B.cols() != n) {
      std::ostringstream os;
      os << "expected shape (" << n << ", " << n << "), got (" << B.rows() << ", " << B.cols() << ")";
      detail::fail("B", os.str());
    }
    check_entries("L", L, true);
    check_entries("Lc", Lc, false, false);  // a centre of mass may lie behind its joint
    check_entries("m", m, false);
    check_entries("I", I, false);
    check_scalar("m_load", m_load, false);
    check_scalar("g0", g0, false, false);
    check_friction(B);
    L_ = L;
    Lc_ = Lc;
    m_ = m;
    I_ = I;
    B_ = B;
    friction_ = friction_structure(B);
    m_load_ = m_load;
    g0_ = g0;
  }

  static void check_scalar(const std::string& what, const Scalar& s, bool strictly_positive,
                           bool non_negative = true) {
    const double v = value_of(s);
    if (!std::isfinite(v)) detail::fail(what, "must be finite, got " + detail::num(v));
    if (strictly_positive && !(v > 0)) detail::fail(what, "must be > 0, got " + detail::num(v));
    if (non_negative && !(v >= 0)) detail::fail(what, "must be >= 0, got " + detail::num(v));
  }

  template <typename D>
  static void check_entries(const char* what, const Eigen::MatrixBase<D>& v, bool strictly_positive,
                            bool non_negative = true) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      check_scalar(std::string(what) + "[" + std::to_string(i) + "]", Scalar(v(i)), strictly_positive, non_negative);
  }

  template <typename DB>
  static void check_friction(const Eigen::MatrixBase<DB>& B) {
    const long n = B.rows();
    Eigen::MatrixXd Bv(n, n);
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j) {
        Bv(i, j) = value_of(B(i, j));
        if (!std::isfinite(Bv(i, j)))
          detail::fail("B[" + std::to_string(i) + "," + std::to_string(j) + "]", "must be finite");
      }
    const double scale = std::max(1.0, Bv.cwiseAbs().maxCoeff());
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < i; ++j)
        if (std::abs(Bv(i, j) - Bv(j, i)) > 1e-12 * scale)
          detail::fail("B[" + std::to_string(i) + "," + std::to_string(j) + "]", "B must be symmetric");
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Bv, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (lmin < -1e-12 * scale)
      detail::fail("B", "must be positive semidefinite, smallest eigenvalue " + detail::num(lmin));
  }

  template <typename DB>
  static Friction friction_structure(const Eigen::MatrixBase<DB>& B) {
    bool diagonal_only = true, any = false;
    for (Eigen::Index i = 0; i < B.rows(); ++i)
      for (Eigen::Index j = 0; j < B.cols(); ++j)
        if (value_of(B(i, j)) != 0) {
          any = true;
          diagonal_only = diagonal_only && i == j;
        }
    return !any ? Friction::none : diagonal_only ? Friction::diagonal : Friction::full;
  }

  Vector L_, Lc_, m_, I_;
  Matrix B_;
  Friction friction_ = Friction::none;
  Scalar m_load_, g0_;
};

using Modeld = Model<double>;
using Modelf = Model<float>;

}  // namespace nrplanar
