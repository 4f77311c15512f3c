/// @file model.hpp
/// The immutable parameters of an n-R planar arm (paper section 2): link lengths, centres of mass,
/// masses, inertias, viscous friction, a point load at the tip and gravity.
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <sstream>
#include <string>

#include "catalog.hpp"
#include "scalar.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// How the viscous friction matrix is structured, found once at construction so that the O(n) algorithms stay
/// O(n): no friction costs nothing, a diagonal B costs n multiply-adds, a full B n^2.
enum class Friction { none, diagonal, full };

/// The parameters of an arm given link by link (a catalog kind: the [arm] section of a run file, Model(...) in
/// Python). Checked by catalog::check and check(n): sizes, finite values, L > 0, m, I, m_load >= 0, B symmetric
/// positive semidefinite.
template <typename Scalar, int N = Eigen::Dynamic>
struct ArmParams {
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using Matrix = Eigen::Matrix<Scalar, N, N>;  ///< (dim n x n)
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "links", "Model",
      "An n-R arm given link by link: link i has length L[i], its centre of mass at Lc[i] from joint i, mass m[i] "
      "and moment of inertia I[i] about its centre of mass; B is the viscous friction, m_load a point mass at the "
      "tip, g0 the gravity along -y."};
  Vector L = catalog::unset<Vector>();   ///< [m] (dim n)
  Vector Lc = catalog::unset<Vector>();  ///< [m] (dim n)
  Vector m = catalog::unset<Vector>();   ///< [kg] (dim n)
  Vector I = catalog::unset<Vector>();   ///< [kg m^2] (dim n)
  Matrix B = catalog::unset<Matrix>();   ///< [N m s/rad] (dim n x n); not given: no friction
  Scalar m_load = Scalar(0);         ///< [kg]
  Scalar g0 = Scalar(9.81);          ///< [m/s^2]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(L, "m", "link lengths", catalog::positive(), catalog::required),
        NRPLANAR_FIELD(Lc, "m", "distance from joint i to the centre of mass of link i (may lie behind the joint)",
                       catalog::any(), catalog::required),
        NRPLANAR_FIELD(m, "kg", "link masses", catalog::nonnegative(), catalog::required),
        NRPLANAR_FIELD(I, "kg m^2", "moments of inertia about the centres of mass", catalog::nonnegative(),
                       catalog::required),
        NRPLANAR_FIELD(B, "N m s/rad",
                       "viscous friction matrix, symmetric positive semidefinite (a number b stands for b I, n "
                       "numbers for a diagonal; none: no friction)"),
        NRPLANAR_FIELD(m_load, "kg", "point mass at the tip", catalog::nonnegative()),
        NRPLANAR_FIELD(g0, "m/s^2", "gravitational acceleration along -y (0: a horizontal plane)"));
  }
  /// The rules between fields: every vector as long as L, B n x n, symmetric positive semidefinite.
  void check(long n) const;
};

/// The parameters of n identical slender rods (Model.uniform; an [arm] section with n, length, ...).
template <typename Scalar>
struct UniformArmParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "uniform", "Model.uniform",
      "n identical slender rods: centre of mass at mid-length, I = mass length^2 / 12, friction b at every joint "
      "(B = b I). Featherstone's planar(n) uses the same links with length 1 and mass 1."};
  long n = 3;                   ///< the number of joints
  Scalar length = Scalar(1);    ///< [m]
  Scalar mass = Scalar(1);      ///< [kg]
  Scalar friction = Scalar(0);  ///< [N m s/rad]
  Scalar m_load = Scalar(0);    ///< [kg]
  Scalar g0 = Scalar(9.81);     ///< [m/s^2]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(n, "", "number of links", catalog::at_least(1)),
        NRPLANAR_FIELD(length, "m", "length of every link", catalog::positive()),
        NRPLANAR_FIELD(mass, "kg", "mass of every link", catalog::nonnegative()),
        NRPLANAR_FIELD(friction, "N m s/rad", "viscous friction at every joint", catalog::nonnegative()),
        NRPLANAR_FIELD(m_load, "kg", "point mass at the tip", catalog::nonnegative()),
        NRPLANAR_FIELD(g0, "m/s^2", "gravitational acceleration along -y (0: a horizontal plane)"));
  }
};

/// \brief The immutable parameters of an n-R planar manipulator moving in the vertical x-y plane, gravity along -y.
///
/// Joint i turns link i about z; the absolute angle of link i is phi_i = q_1 + ... + q_i (eq. 2).
/// Immutable after construction, so one Model can be shared by many threads, each with its own Data.
/// \tparam Scalar double, float, Eigen::AutoDiffScalar, or any type that behaves like a real number.
/// \tparam N      number of joints at compile time, or Eigen::Dynamic.
template <typename Scalar_, int N_ = Eigen::Dynamic>
class Model {
 public:
  using Scalar = Scalar_;                      ///< the scalar of every parameter
  static constexpr int N = N_;                 ///< the number of joints, or Eigen::Dynamic
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using Matrix = Eigen::Matrix<Scalar, N, N>;  ///< (dim n x n)
  using Params = ArmParams<Scalar, N>;         ///< the catalog's parameters of an arm (uniform rods)

  /// \param L  link lengths l_i > 0 [m] (dim n)
  /// \param Lc distances l_c,i from joint i to the centre of mass of link i [m] (dim n)
  /// \param m  link masses m_i >= 0 [kg] (dim n)
  /// \param I  moments of inertia about the centres of mass I_i >= 0 [kg m^2] (dim n)
  /// \param B  viscous friction matrix, symmetric positive semidefinite [N m s/rad] (dim n x n)
  /// \param m_load point mass at the tip >= 0 [kg]
  /// \param g0 gravitational acceleration along -y [m/s^2]; 0 gives a horizontal plane
  /// \throws ParameterError naming the parameter and the index of the first bad value.
  template <typename DL, typename DLc, typename Dm, typename DI, typename DB>
  Model(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc, const Eigen::MatrixBase<Dm>& m,
        const Eigen::MatrixBase<DI>& I, const Eigen::MatrixBase<DB>& B, const Scalar& m_load = Scalar(0),
        const Scalar& g0 = Scalar(9.81))
      : Model(params_of(L, Lc, m, I, B, m_load, g0)) {}

  /// The same without friction (B = 0).
  template <typename DL, typename DLc, typename Dm, typename DI>
  Model(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc, const Eigen::MatrixBase<Dm>& m,
        const Eigen::MatrixBase<DI>& I)
      : Model(params_of(L, Lc, m, I, Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>(), Scalar(0),
                        Scalar(9.81))) {}

  /// From the link-by-link parameters; B not given (catalog::unset) means no friction.
  /// \throws ParameterError naming the parameter and the index of the first bad value.
  explicit Model(const Params& p) {
    if (p.L.size() < 1) detail::fail("L", "must be a vector with at least one entry");
    if (N != Eigen::Dynamic) detail::check_size("L", p.L.size(), N);
    catalog::check(p, p.L.size());
    const long n = p.L.size();
    L_ = p.L;
    Lc_ = p.Lc;
    m_ = p.m;
    I_ = p.I;
    if (catalog::is_unset(p.B)) B_ = Matrix::Zero(n, n);
    else B_ = p.B;
    friction_ = friction_structure(B_);
    m_load_ = p.m_load;
    g0_ = p.g0;
  }

  /// n identical slender rods (UniformArmParams): length `length`, mass `mass`, centre of mass at mid-length,
  /// I = mass length^2 / 12, friction b at every joint.
  static Model uniform(const UniformArmParams<Scalar>& u) {
    catalog::check(u);
    if (N != Eigen::Dynamic && u.n != N) detail::fail("n", "must match N = " + std::to_string(N) + ", got " + std::to_string(u.n));
    const int n = static_cast<int>(u.n);
    Params p;
    p.L = Vector::Constant(n, u.length);
    p.Lc = p.L / Scalar(2);
    p.m = Vector::Constant(n, u.mass);
    p.I = p.m * u.length * u.length / Scalar(12);
    if (value_of(u.friction) != 0) p.B = u.friction * Matrix::Identity(n, n);
    p.m_load = u.m_load;
    p.g0 = u.g0;
    return Model(p);
  }
  /// The same with the parameters as arguments.
  static Model uniform(int n = (N == Eigen::Dynamic ? 3 : N), const Scalar& length = Scalar(1),
                       const Scalar& mass = Scalar(1), const Scalar& friction = Scalar(0),
                       const Scalar& m_load = Scalar(0), const Scalar& g0 = Scalar(9.81)) {
    UniformArmParams<Scalar> u;
    u.n = n;
    u.length = length;
    u.mass = mass;
    u.friction = friction;
    u.m_load = m_load;
    u.g0 = g0;
    return uniform(u);
  }

  int n() const { return static_cast<int>(L_.size()); }  ///< the number of joints
  const Vector& L() const { return L_; }    ///< link lengths [m] (dim n)
  const Vector& Lc() const { return Lc_; }  ///< centre-of-mass distances [m] (dim n)
  const Vector& m() const { return m_; }    ///< link masses [kg] (dim n)
  const Vector& I() const { return I_; }    ///< moments of inertia about the centres of mass [kg m^2] (dim n)
  const Matrix& B() const { return B_; }    ///< viscous friction [N m s/rad] (dim n x n)
  const Scalar& m_load() const { return m_load_; }  ///< tip load [kg]
  const Scalar& g0() const { return g0_; }          ///< gravity along -y [m/s^2]
  /// The structure of B: entries that are exactly zero at construction are skipped by the algorithms.
  Friction friction() const { return friction_; }
  /// The parameters, as given.
  Params params() const {
    Params p;
    p.L = L_;
    p.Lc = Lc_;
    p.m = m_;
    p.I = I_;
    p.B = B_;
    p.m_load = m_load_;
    p.g0 = g0_;
    return p;
  }

  /// The same model on another scalar type (for AutoDiff, float, operation counting).
  template <typename NewScalar>
  Model<NewScalar, N> cast() const {
    return Model<NewScalar, N>(L_.template cast<NewScalar>(), Lc_.template cast<NewScalar>(),
                               m_.template cast<NewScalar>(), I_.template cast<NewScalar>(),
                               B_.template cast<NewScalar>(), NewScalar(m_load_), NewScalar(g0_));
  }

 private:
  template <typename DL, typename DLc, typename Dm, typename DI, typename DB>
  static Params params_of(const Eigen::MatrixBase<DL>& L, const Eigen::MatrixBase<DLc>& Lc,
                          const Eigen::MatrixBase<Dm>& m, const Eigen::MatrixBase<DI>& I,
                          const Eigen::MatrixBase<DB>& B, const Scalar& m_load, const Scalar& g0) {
    const long n = L.size();
    if (L.cols() != 1 || n < 1) detail::fail("L", "must be a vector with at least one entry");
    if (N != Eigen::Dynamic) detail::check_size("L", n, N);
    detail::check_size("Lc", Lc.size(), n);
    detail::check_size("m", m.size(), n);
    detail::check_size("I", I.size(), n);
    Params p;
    p.L = L;
    p.Lc = Lc;
    p.m = m;
    p.I = I;
    if (B.size() > 0) {
      if (B.rows() != n || B.cols() != n) {
        std::ostringstream os;
        os << "expected shape (" << n << ", " << n << "), got (" << B.rows() << ", " << B.cols() << ")";
        detail::fail("B", os.str());
      }
      p.B = B;
    }
    p.m_load = m_load;
    p.g0 = g0;
    return p;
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

template <typename Scalar, int N>
void ArmParams<Scalar, N>::check(long /*n*/) const {
  const long n = L.size();  // the arm's size is that of L, whatever the caller knew
  detail::check_size("Lc", Lc.size(), n);
  detail::check_size("m", m.size(), n);
  detail::check_size("I", I.size(), n);
  if (catalog::is_unset(B)) return;
  if (B.rows() != n || B.cols() != n)
    detail::fail("B", "expected shape (" + std::to_string(n) + ", " + std::to_string(n) + "), got (" +
                          std::to_string(B.rows()) + ", " + std::to_string(B.cols()) + ")");
  // Positive semidefiniteness where B has off-diagonal terms only: a zero or diagonal B needs no factorisation
  // (a diagonal needs its entries >= 0), so that large arms stay cheap to build.
  bool diagonal = true;
  double scale = 1.0;
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j) {
      const double b = value_of(B(i, j));
      scale = std::max(scale, std::abs(b));
      if (i != j && b != 0) diagonal = false;
    }
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < i; ++j)
      if (std::abs(value_of(B(i, j)) - value_of(B(j, i))) > 1e-12 * scale)
        detail::fail("B[" + std::to_string(i) + "," + std::to_string(j) + "]", "B must be symmetric");
  if (diagonal) {
    for (long i = 0; i < n; ++i)
      if (value_of(B(i, i)) < 0)
        detail::fail("B[" + std::to_string(i) + "," + std::to_string(i) + "]",
                     "must be >= 0 (B positive semidefinite), got " + detail::num(value_of(B(i, i))));
    return;
  }
  Eigen::MatrixXd Bv(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j) Bv(i, j) = value_of(B(i, j));
  // LDL^T with symmetric pivoting: B = P^T L D L^T P is positive semidefinite exactly when D >= 0.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Bv);
  const double dmin = ldlt.vectorD().minCoeff();
  if (ldlt.info() != Eigen::Success || dmin < -1e-12 * scale)
    detail::fail("B", "must be positive semidefinite, its LDL^T factor has the pivot " + detail::num(dmin));
}

using Modeld = Model<double>;  ///< the dynamic-size model in double
using Modelf = Model<float>;   ///< the dynamic-size model in float

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
