/// @file regressor.hpp
/// The dynamics are linear in the inertial and friction parameters: the planar regressor
/// tau = Y(q, qd, qdd) theta of the standard parameters, the base (minimal, identifiable) parameters theta_b with
/// tau = Y_b(q, qd, qdd) theta_b, and the map theta_b = K theta. Both regressors in O(n^2) from the linearity of
/// the Newton-Euler recursion; nothing is differentiated symbolically.
///
/// **Standard parameters** (Khalil and Dombre, "Modeling, identification and control of robots", ch. 9 and 12,
/// notation ZZ, MX, M; the centre of mass lies on the link axis in this model, so MY_i = 0 is not a parameter):
///   ZZ_i = I_i + m_i Lc_i^2 (inertia about joint i), MX_i = m_i Lc_i (first moment along the link), M_i = m_i,
///   the tip load m_load, and the friction entries: none; B_ii (diagonal B, one per joint); or the n(n+1)/2 entries
///   B_ij, i <= j, of a full symmetric B (the column of B_ij, i < j, is e_i qd_j + e_j qd_i).
///   Order: ZZ_0..ZZ_{n-1}, MX_0.., M_0.., m_load, then friction (the diagonal first, then B_ij, i < j, row by row).
///
/// **Y from the Newton-Euler recursion.** The link inertia about its joint is linear in its parameters,
/// I_i = ZZ_i A_ZZ + MX_i A_MX + M_i A_M (spatial.hpp: [ZZ 0 MX; 0 M 0; MX 0 M]), and so is the net force of the
/// link, f_i = I_i a_i + v_i x* I_i v_i = sum_k theta_ik w_ik with w_ik = A_k a_i + v_i x* A_k v_i, where v_i, a_i
/// come from the parameter-free forward pass of rnea (gravity as the base acceleration [0, 0, g0]). With
/// v = [w, vx, vy] and a = [ax0, ax, ay] (ax0 the angular acceleration):
///   w_ZZ = [ax0, 0, 0],   w_MX = [ay + w vx, -w^2, ax0],   w_M = [0, ax - w vy, ay + w vx].
/// The backward pass sums the forces inward, tau_j = S^T sum_{i >= j} (X_{j+1}^T ... X_i^T) f_i, so column ik of Y
/// is Y(j, ik) = S^T (X_{j+1}^T ... X_i^T) w_ik for j <= i and 0 for j > i: one inward pass per link and parameter,
/// O(n^2) for the whole matrix (which has O(n^2) entries). A pure moment passes unchanged, so Y(j, ZZ_i) = ax0_i =
/// qdd_0 + ... + qdd_i. The load is a point mass at (L_{n-1}, 0) of the last link, so its column is
/// L_{n-1}^2 Y_ZZ,n-1 + L_{n-1} Y_MX,n-1 + Y_M,n-1 (Model's definition, spatial.hpp link_inertia).
///
/// **Regrouping (base parameters).** For a chain of parallel revolute joints (Gautier and Khalil, "Direct
/// calculation of minimum set of inertial parameters of serial robots", IEEE T-RA 6(3), 1990; Khalil and Dombre
/// ch. 12.5): M_{i+1} alone (ZZ_{i+1} = MX_{i+1} = 0) is a point mass on the axis of joint i+1, which is the point
/// (L_i, 0) of link i; a point mass has no rotational inertia, so it moves the same whether it belongs to link i or
/// to link i+1. In spatial terms X_{i+1}^T A_M X_{i+1} = [L_i^2 0 L_i; 0 1 0; L_i 0 1] = L_i^2 A_ZZ + L_i A_MX + A_M
/// whatever q_{i+1}, hence
///   Y_M,i+1 = L_i^2 Y_ZZ,i + L_i Y_MX,i + Y_M,i,   Y_load = L_{n-1}^2 Y_ZZ,n-1 + L_{n-1} Y_MX,n-1 + Y_M,n-1,
/// and Y_M,0 = 0 (a point mass on the fixed axis of joint 0 neither moves nor turns). Eliminating the M columns from
/// the tip inwards moves each mass onto the first and second moments of the link before it:
///   ZZR_i = ZZ_i + L_i^2 M+_{i+1},   MXR_i = MX_i + L_i M+_{i+1},   M+_{i+1} = M_{i+1} + ... + M_{n-1} + m_load,
/// the mass outboard of joint i+1 (M+_n = m_load). The first link turns about a fixed axis: its MX column is
/// (g0 cos q_0) e_0 (w_MX of link 0 is [g0 cos q_0, -qd_0^2, qdd_0]), so without gravity (g0 = 0) MXR_0 is not
/// identifiable and is left out. The friction columns are odd in qd while the inertial ones are even (qd enters
/// them quadratically), and distinct B entries have distinct columns, so every friction entry stays.
///   Base parameters: ZZR_0..ZZR_{n-1}, MXR_0..MXR_{n-1} (MXR_1.. when g0 = 0), then the friction entries:
///   2n (2n - 1 without gravity) + 0, n or n(n+1)/2. The base regressor Y_b is the matching subset of Y's columns.
/// That nothing else can be removed (minimality) is Gautier and Khalil's result for this chain; test_regressor
/// checks it numerically: the stacked Y_b of random states has full column rank while Y has exactly p - pb
/// dependent columns, for n = 1..10, with and without gravity and friction.
///
/// The layout (which friction entries, whether MXR_0 is there) is fixed when the workspace RegressorData is built;
/// every call after that is allocation-free, for any Scalar and a fixed or dynamic N.
#pragma once

#include <nrplanar/abi.hpp>

#include <string>
#include <vector>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Workspace, layout and results of the regressor calls for one thread: sized once from a Model (the only step
/// that allocates, for a dynamic N; a fixed N stores everything inline).
template <typename Scalar_, int N_ = Eigen::Dynamic>
struct RegressorData {
  using Scalar = Scalar_;       ///< the scalar of the regressor
  static constexpr int N = N_;  ///< the number of joints, or Eigen::Dynamic
  /// Most standard (PMax) and base (PbMax) parameters for a fixed N: with a full friction matrix.
  static constexpr int PMax = (N == Eigen::Dynamic ? Eigen::Dynamic : 3 * N + 1 + N * (N + 1) / 2);
  /// Most base parameters for a fixed N (see PMax).
  static constexpr int PbMax = (N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N + N * (N + 1) / 2);
  /// The storage order of Y and Yb (Eigen wants a 1 x p matrix row-major).
  static constexpr int Layout = (N == 1 ? Eigen::RowMajor : Eigen::ColMajor);
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using MatrixY = Eigen::Matrix<Scalar, N, Eigen::Dynamic, Layout, N, PMax>;    ///< (dim n x p)
  using MatrixYb = Eigen::Matrix<Scalar, N, Eigen::Dynamic, Layout, N, PbMax>;  ///< (dim n x pb)
  using VectorP = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, PMax, 1>;    ///< (dim p)
  using VectorPb = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, PbMax, 1>;  ///< (dim pb)

  /// \param model    the arm: its n, lengths L and whether g0 = 0 fix the layout (the inertial values do not matter)
  /// \param friction_layout which friction entries are parameters: none, diagonal (B_ii) or full (B_ij, i <= j)
  RegressorData(const Model<Scalar, N>& model, Friction friction_layout)
      : n(model.n()),
        friction(friction_layout),
        gravity(value_of(model.g0()) != 0),
        nf(friction_layout == Friction::none ? 0 : friction_layout == Friction::diagonal ? n : n * (n + 1) / 2),
        p(3 * n + 1 + nf),
        pb(2 * n - (gravity ? 0 : 1) + nf),
        Y(MatrixY::Zero(n, p)),
        Yb(MatrixYb::Zero(n, pb)),
        theta(VectorP::Zero(p)),
        theta_b(VectorPb::Zero(pb)),
        cq(Vector::Zero(n)),
        sq(Vector::Zero(n)) {}

  /// The layout with the friction entries of the model's own B (Model::friction).
  explicit RegressorData(const Model<Scalar, N>& model) : RegressorData(model, model.friction()) {}

  int n;             ///< number of joints
  Friction friction; ///< the friction entries among the parameters
  bool gravity;      ///< g0 != 0: MXR_0 is a base parameter
  int nf;            ///< number of friction parameters: 0, n or n(n+1)/2
  int p;             ///< number of standard parameters, 3n + 1 + nf
  int pb;            ///< number of base parameters, 2n + nf (2n - 1 + nf without gravity)
  MatrixY Y;         ///< regressor: tau = Y theta [N m per unit of each parameter] (dim n x p)
  MatrixYb Yb;       ///< base_regressor: tau = Yb theta_b (dim n x pb)
  VectorP theta;     ///< standard_parameters of a model [kg m^2, kg m, kg, kg, N m s/rad] (dim p)
  VectorPb theta_b;  ///< base_parameters of a model (dim pb)
  Vector cq;         ///< workspace: cos q_i (dim n)
  Vector sq;         ///< workspace: sin q_i (dim n)

  int col_ZZ(int i) const { return i; }          ///< the column of ZZ_i among the standard parameters
  int col_MX(int i) const { return n + i; }      ///< the column of MX_i among the standard parameters
  int col_M(int i) const { return 2 * n + i; }   ///< the column of M_i among the standard parameters
  int col_load() const { return 3 * n; }         ///< the column of the load's mass among the standard parameters
  int col_ZZR(int i) const { return i; }         ///< the column of ZZR_i among the base parameters
  /// The column of MXR_i among the base parameters (MXR_0 only with gravity).
  int col_MXR(int i) const { return n + i - (gravity ? 0 : 1); }
  int first_MXR() const { return gravity ? 0 : 1; }  ///< the first i with an MXR_i: 0 with gravity, else 1

  /// Calls f(k, i, j) for friction parameter k, the entry B_ij (i <= j), in the layout's order.
  template <typename F>
  void for_each_friction(F&& f) const {
    if (friction == Friction::none) return;
    for (int i = 0; i < n; ++i) f(i, i, i);
    if (friction == Friction::diagonal) return;
    int k = n;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) f(k++, i, j);
  }

  /// Names of the standard parameters, in order: "ZZ[0]", "MX[0]", "M[0]", "m_load", "B[0,0]", "B[0,1]", ...
  std::vector<std::string> standard_names() const {
    std::vector<std::string> names;
    for (const char* kind : {"ZZ", "MX", "M"})
      for (int i = 0; i < n; ++i) names.push_back(std::string(kind) + "[" + std::to_string(i) + "]");
    names.emplace_back("m_load");
    append_friction_names(names);
    return names;
  }

  /// Names of the base parameters, in order: "ZZR[0]", ..., "MXR[0]" (with gravity), ..., then the friction entries.
  std::vector<std::string> base_names() const {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back("ZZR[" + std::to_string(i) + "]");
    for (int i = first_MXR(); i < n; ++i) names.push_back("MXR[" + std::to_string(i) + "]");
    append_friction_names(names);
    return names;
  }

 private:
  void append_friction_names(std::vector<std::string>& names) const {
    for_each_friction([&](int, int i, int j) { names.push_back("B[" + std::to_string(i) + "," + std::to_string(j) + "]"); });
  }
};

namespace detail {
/// Checks that rd was built for this model: the same n, and g0 = 0 or not as at construction (the layout).
template <typename Scalar, int N>
void check_layout(const Model<Scalar, N>& model, const RegressorData<Scalar, N>& rd) {
  if (rd.n != model.n()) fail("rdata", "was built for a model with " + std::to_string(rd.n) + " joints");
  if (rd.gravity != (value_of(model.g0()) != 0))
    fail("rdata", "was built for a model with g0 " + std::string(rd.gravity ? "!= 0" : "= 0") + ", this one has g0 = " +
                      num(value_of(model.g0())));
}

/// check_layout, and q, qd, qdd must be column vectors of n entries.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
void check_regressor_args(const Model<Scalar, N>& model, const RegressorData<Scalar, N>& rd,
                          const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd,
                          const Eigen::MatrixBase<Dqdd>& qdd) {
  check_layout(model, rd);
  const auto joint_vector = [&](const char* what, long cols, long size) {
    if (cols != 1) fail(what, "must be a column vector");
    check_size(what, size, model.n());
  };
  joint_vector("q", q.cols(), q.size());
  joint_vector("qd", qd.cols(), qd.size());
  joint_vector("qdd", qdd.cols(), qdd.size());
}

/// A zero with the derivative layout of the model's scalars: Eigen's AutoDiffScalar<VectorXd> cannot mix the empty
/// derivatives of a literal Scalar(0) with sized ones, so the regressor's zeros are made from g0 (0 for double).
template <typename Scalar, int N>
Scalar coherent_zero(const Model<Scalar, N>& model) {
  return model.g0() - model.g0();
}

/// The forward pass of rnea without the inertias: calls link(i, v_i, a_i) with the velocity and acceleration of
/// every link (gravity as the base acceleration [0, 0, g0]) and leaves cos q, sin q in rd for the inward passes.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd, typename F>
void regressor_forward(const Model<Scalar, N>& model, RegressorData<Scalar, N>& rd, const Eigen::MatrixBase<Dq>& q,
                       const Eigen::MatrixBase<Dqd>& qd, const Eigen::MatrixBase<Dqdd>& qdd, F&& link) {
  using std::cos;
  using std::sin;
  const Scalar zero = coherent_zero(model);
  Vector3<Scalar> v(zero, zero, zero);
  Vector3<Scalar> a(zero, zero, model.g0());
  for (int i = 0; i < rd.n; ++i) {
    rd.cq(i) = cos(q(i));
    rd.sq(i) = sin(q(i));
    const PlanarTransform<Scalar> X{rd.cq(i), rd.sq(i), i > 0 ? model.L()(i - 1) : zero};
    v = X.apply(v);
    v(0) += qd(i);
    a = X.apply(a);
    a(0) += qdd(i);
    a(1) += qd(i) * v(2);  // + qd_i v_i x S (cross_axis, without its zero entry)
    a(2) -= qd(i) * v(1);
    link(i, v, a);
  }
}

/// Y(j, col) = S^T (X_{j+1}^T ... X_i^T) w for j = i..0: the torques at the joints of the chain up to link i
/// produced by a force w acting on link i (the inward pass of rnea for one column). Needs rd.cq, rd.sq.
template <typename Scalar, int N, typename DY>
void inward_column(const Model<Scalar, N>& model, const RegressorData<Scalar, N>& rd, int i, int col,
                   Vector3<Scalar> w, Eigen::MatrixBase<DY>& Y) {
  for (int j = i; j > 0; --j) {
    Y(j, col) = w(0);
    w = PlanarTransform<Scalar>{rd.cq(j), rd.sq(j), model.L()(j - 1)}.apply_transpose(w);
  }
  Y(0, col) = w(0);
}

/// w_MX = A_MX a + v x* A_MX v: the force of a unit first moment along the link (see the file comment).
template <typename Scalar>
Vector3<Scalar> first_moment_force(const Vector3<Scalar>& v, const Vector3<Scalar>& a) {
  return Vector3<Scalar>(a(2) + v(0) * v(1), -v(0) * v(0), a(0));
}

/// The friction columns from column `offset` on: B_ij qd_j in row i and, for i < j, B_ij qd_i in row j.
template <typename Scalar, int N, typename Dqd, typename DY>
void friction_columns(const RegressorData<Scalar, N>& rd, const Eigen::MatrixBase<Dqd>& qd, int offset,
                      Eigen::MatrixBase<DY>& Y) {
  rd.for_each_friction([&](int k, int i, int j) {
    Y(i, offset + k) = qd(j);
    if (i != j) Y(j, offset + k) = qd(i);
  });
}

/// The structure of B must fit the layout (a diagonal layout cannot hold off-diagonal entries).
template <typename Scalar, int N>
void check_friction_fits(const Model<Scalar, N>& model, const RegressorData<Scalar, N>& rd) {
  if (static_cast<int>(model.friction()) > static_cast<int>(rd.friction))
    fail("B", rd.friction == Friction::none ? "is not zero, but the parameter layout has no friction entries"
                                            : "has off-diagonal entries, but the parameter layout is diagonal");
}
}  // namespace detail

/// \brief The regressor of the standard parameters: tau = Y(q, qd, qdd) theta = rnea(q, qd, qdd), O(n^2).
///
/// Column ik is the torque that parameter k of link i produces per unit, Y(j, ik) = S^T (X_{j+1}^T .. X_i^T) w_ik
/// for j <= i (file comment); then the load column and the friction columns.
///
/// \param model the arm: L, g0 and n are used (the inertial parameters are what Y multiplies)
/// \param rd    workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param qdd   joint accelerations [rad/s^2] (dim n)
/// \return rd.Y (dim n x p), columns in the order of RegressorData::standard_names.
/// \note Y standard_parameters(model) = rnea(model, q, qd, qdd); Y = Yb base_map(model, rd).
///       Cost (OpCounter, diagonal friction): 8 n^2 + 25 n + 3 flops and one sin and cos per joint.
///       Khalil and Dombre, ch. 12.3 (Newton-Euler form).
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
const typename RegressorData<Scalar, N>::MatrixY& regressor(const Model<Scalar, N>& model, RegressorData<Scalar, N>& rd,
                                                            const Eigen::MatrixBase<Dq>& q,
                                                            const Eigen::MatrixBase<Dqd>& qd,
                                                            const Eigen::MatrixBase<Dqdd>& qdd) {
  detail::check_regressor_args(model, rd, q, qd, qdd);
  auto& Y = rd.Y;
  const Scalar zero = detail::coherent_zero(model);
  Y.setConstant(zero);
  detail::regressor_forward(model, rd, q, qd, qdd,
                            [&](int i, const detail::Vector3<Scalar>& v, const detail::Vector3<Scalar>& a) {
                              for (int j = 0; j <= i; ++j) Y(j, rd.col_ZZ(i)) = a(0);  // a moment passes unchanged
                              detail::inward_column(model, rd, i, rd.col_MX(i), detail::first_moment_force(v, a), Y);
                              const detail::Vector3<Scalar> wM(zero, a(1) - v(0) * v(2), a(2) + v(0) * v(1));
                              detail::inward_column(model, rd, i, rd.col_M(i), wM, Y);
                            });
  const int last = rd.n - 1;
  const Scalar& l = model.L()(last);
  Y.col(rd.col_load()) = l * l * Y.col(rd.col_ZZ(last)) + l * Y.col(rd.col_MX(last)) + Y.col(rd.col_M(last));
  detail::friction_columns(rd, qd, rd.col_load() + 1, Y);
  return Y;
}

/// \brief The regressor of the base parameters: tau = Y_b(q, qd, qdd) theta_b = rnea(q, qd, qdd), O(n^2).
///
/// The columns of Y that survive the regrouping: ZZ_i (as ZZR_i), MX_i (as MXR_i; not MX_0 without gravity) and
/// the friction entries.
///
/// \param model the arm: L, g0 and n are used
/// \param rd    workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param qdd   joint accelerations [rad/s^2] (dim n)
/// \return rd.Yb (dim n x pb), columns in the order of RegressorData::base_names.
/// \note Yb base_parameters(model) = rnea(model, q, qd, qdd). Cost (OpCounter, diagonal friction): 4 n^2 + 21 n + 2
///       flops and one sin and cos per joint.
///       Gautier and Khalil, IEEE T-RA 6(3), 1990.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
const typename RegressorData<Scalar, N>::MatrixYb& base_regressor(const Model<Scalar, N>& model,
                                                                  RegressorData<Scalar, N>& rd,
                                                                  const Eigen::MatrixBase<Dq>& q,
                                                                  const Eigen::MatrixBase<Dqd>& qd,
                                                                  const Eigen::MatrixBase<Dqdd>& qdd) {
  detail::check_regressor_args(model, rd, q, qd, qdd);
  auto& Y = rd.Yb;
  Y.setConstant(detail::coherent_zero(model));
  detail::regressor_forward(model, rd, q, qd, qdd,
                            [&](int i, const detail::Vector3<Scalar>& v, const detail::Vector3<Scalar>& a) {
                              for (int j = 0; j <= i; ++j) Y(j, rd.col_ZZR(i)) = a(0);
                              if (i >= rd.first_MXR())
                                detail::inward_column(model, rd, i, rd.col_MXR(i), detail::first_moment_force(v, a), Y);
                            });
  detail::friction_columns(rd, qd, 2 * rd.n - rd.first_MXR(), Y);
  return Y;
}

/// \brief The standard parameters of a model: ZZ_i = I_i + m_i Lc_i^2, MX_i = m_i Lc_i, M_i = m_i, m_load and the
/// friction entries of B in the layout of rd.
///
/// \return rd.theta (dim p) [kg m^2, kg m, kg, kg, N m s/rad], in the order of RegressorData::standard_names.
/// \throws ParameterError ("B") when the model's B has entries that the layout leaves out.
template <typename Scalar, int N>
const typename RegressorData<Scalar, N>::VectorP& standard_parameters(const Model<Scalar, N>& model,
                                                                      RegressorData<Scalar, N>& rd) {
  detail::check_layout(model, rd);
  detail::check_friction_fits(model, rd);
  for (int i = 0; i < rd.n; ++i) {
    const Scalar& m = model.m()(i);
    const Scalar& lc = model.Lc()(i);
    rd.theta(rd.col_ZZ(i)) = model.I()(i) + m * lc * lc;
    rd.theta(rd.col_MX(i)) = m * lc;
    rd.theta(rd.col_M(i)) = m;
  }
  rd.theta(rd.col_load()) = model.m_load();
  rd.for_each_friction([&](int k, int i, int j) { rd.theta(rd.col_load() + 1 + k) = model.B()(i, j); });
  return rd.theta;
}

/// \brief The base parameters of a model by the regrouping rules (file comment), tip to base:
/// ZZR_i = ZZ_i + L_i^2 M+_{i+1}, MXR_i = MX_i + L_i M+_{i+1}, M+_i = m_i + M+_{i+1}, M+_n = m_load. O(n).
///
/// \return rd.theta_b (dim pb) [kg m^2, kg m, N m s/rad], in the order of RegressorData::base_names.
/// \throws ParameterError ("B") when the model's B has entries that the layout leaves out.
/// \note base_regressor(q, qd, qdd) theta_b = rnea(q, qd, qdd) for every state.
template <typename Scalar, int N>
const typename RegressorData<Scalar, N>::VectorPb& base_parameters(const Model<Scalar, N>& model,
                                                                   RegressorData<Scalar, N>& rd) {
  detail::check_layout(model, rd);
  detail::check_friction_fits(model, rd);
  Scalar outboard = model.m_load();  // M+_{i+1}
  for (int i = rd.n - 1; i >= 0; --i) {
    const Scalar& m = model.m()(i);
    const Scalar& lc = model.Lc()(i);
    const Scalar& l = model.L()(i);
    rd.theta_b(rd.col_ZZR(i)) = model.I()(i) + m * lc * lc + l * l * outboard;
    if (i >= rd.first_MXR()) rd.theta_b(rd.col_MXR(i)) = m * lc + l * outboard;
    outboard += m;
  }
  const int offset = 2 * rd.n - rd.first_MXR();
  rd.for_each_friction([&](int k, int i, int j) { rd.theta_b(offset + k) = model.B()(i, j); });
  return rd.theta_b;
}

/// \brief The linear map from the standard to the base parameters, theta_b = K theta, with Y = Y_b K.
///
/// Row ZZR_i has 1 at ZZ_i and L_i^2 at M_k (k > i) and at m_load; row MXR_i has 1 at MX_i and L_i at M_k (k > i)
/// and at m_load; the friction rows are the identity. Depends on the lengths L only.
/// \return K (dim pb x p), a new matrix: an analysis call, not for a control loop (it allocates).
template <typename Scalar, int N>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> base_map(const Model<Scalar, N>& model,
                                                              const RegressorData<Scalar, N>& rd) {
  detail::check_layout(model, rd);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> K =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(rd.pb, rd.p);
  for (int i = 0; i < rd.n; ++i) {
    const Scalar& l = model.L()(i);
    K(rd.col_ZZR(i), rd.col_ZZ(i)) = Scalar(1);
    for (int k = i + 1; k < rd.n; ++k) K(rd.col_ZZR(i), rd.col_M(k)) = l * l;
    K(rd.col_ZZR(i), rd.col_load()) = l * l;
    if (i < rd.first_MXR()) continue;
    K(rd.col_MXR(i), rd.col_MX(i)) = Scalar(1);
    for (int k = i + 1; k < rd.n; ++k) K(rd.col_MXR(i), rd.col_M(k)) = l;
    K(rd.col_MXR(i), rd.col_load()) = l;
  }
  const int offset = 2 * rd.n - rd.first_MXR();
  rd.for_each_friction([&](int k, int, int) { K(offset + k, rd.col_load() + 1 + k) = Scalar(1); });
  return K;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
