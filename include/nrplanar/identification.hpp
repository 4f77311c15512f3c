/// @file identification.hpp
/// Least-squares identification of the base parameters (regressor.hpp) from samples of a run, with standard errors,
/// the condition number of the excitation, and a clear error naming the base parameters that a singular excitation
/// leaves unidentified.
///
/// The k samples stack into W theta_b = y, W = [Y_b(q_1, qd_1, qdd_1); ...] (dim kn x pb), y = [tau_1; ...] (kn).
/// The columns are scaled to unit norm (so that neither the rank decision nor the condition number depends on the
/// parameters' units), W D^-1 = Q R (Householder), R = U S V^T (SVD of the small pb x pb factor): the rank is the
/// number of singular values above max(kn, pb) eps s_max (numpy's matrix_rank rule), the estimate
/// theta_b = D^-1 V S^-1 U^T Q^T y, the residual variance sigma^2 = |y - W theta_b|^2 / (kn - pb) and the covariance
/// sigma^2 (W^T W)^-1 = sigma^2 D^-1 V S^-2 V^T D^-1 (ordinary least squares with independent torque errors of equal
/// variance: Gautier, "Numerical calculation of the base inertial parameters of robots", J. Robotic Systems, 1991;
/// Swevers et al., "Optimal robot excitation and identification", IEEE T-RA 13(5), 1997).
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "regressor.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// A run that does not excite every base parameter: the stacked regressor is rank deficient. A
/// std::invalid_argument (Python: ValueError) whose message names the parameters in the unidentified combinations.
class ExcitationError : public std::invalid_argument {
 public:
  /// \param message the whole message, unexcited the names of the parameters it could not identify
  ExcitationError(const std::string& message, std::vector<std::string> unexcited)
      : std::invalid_argument(message), unexcited_(std::move(unexcited)) {}
  /// Names of the base parameters (RegressorData::base_names) that enter a combination the samples cannot see.
  const std::vector<std::string>& unexcited() const { return unexcited_; }

 private:
  std::vector<std::string> unexcited_;
};

/// The estimated base parameters of one identification, in the order of `names`.
struct Identification {
  std::vector<std::string> names;  ///< base parameter names (RegressorData::base_names)
  Eigen::VectorXd theta;           ///< estimates [kg m^2, kg m, N m s/rad] (dim pb)
  Eigen::VectorXd std_error;       ///< standard errors sqrt(diag(covariance)), same units (dim pb)
  Eigen::MatrixXd covariance;      ///< sigma^2 (W^T W)^-1 (dim pb x pb)
  double sigma = 0;                ///< residual standard deviation sqrt(|y - W theta|^2 / (kn - pb)) [N m]
  double condition = 0;            ///< condition number of the stacked regressor with unit-norm columns
  long samples = 0;                ///< k, the number of samples used
};

namespace detail {
/// Checks one (k x n) sample matrix: its shape and finite entries; ParameterError names it and the entry ("tau[4,1]").
template <typename D>
void check_samples(const char* what, const Eigen::MatrixBase<D>& X, long k, long n) {
  if (X.rows() != k || X.cols() != n)
    fail(what, "expected shape (" + std::to_string(k) + ", " + std::to_string(n) + "), got (" +
                   std::to_string(X.rows()) + ", " + std::to_string(X.cols()) + ")");
  for (long s = 0; s < k; ++s)
    for (long j = 0; j < n; ++j)
      if (!std::isfinite(double(X(s, j))))
        fail(std::string(what) + "[" + std::to_string(s) + "," + std::to_string(j) + "]",
             "must be finite, got " + num(double(X(s, j))));
}
}  // namespace detail

/// \brief Least-squares estimate of the base parameters from k samples of a run, with standard errors.
///
/// \param model    the arm: its lengths L and g0 are known geometry; the inertial values and B are not used
/// \param friction which friction entries to identify (none, diagonal, full)
/// \param Q        joint angles [rad] (dim k x n), one sample per row
/// \param Qd       joint velocities [rad/s] (dim k x n)
/// \param Qdd      joint accelerations [rad/s^2] (dim k x n)
/// \param Tau      measured joint torques [N m] (dim k x n)
/// \return the estimates, their standard errors and covariance, the residual sigma and the condition number.
/// \throws ParameterError for a wrong shape, a non-finite sample, or kn <= pb (no degree of freedom left for sigma);
///         ExcitationError when the samples do not identify every base parameter (it names them).
/// \note From noise-free samples of the model itself the estimate is base_parameters(model) to about
///       condition * eps. Allocates (the stacked regressor): an offline call.
template <int N, typename DQ, typename DQd, typename DQdd, typename DT>
Identification identify(const Model<double, N>& model, Friction friction, const Eigen::MatrixBase<DQ>& Q,
                        const Eigen::MatrixBase<DQd>& Qd, const Eigen::MatrixBase<DQdd>& Qdd,
                        const Eigen::MatrixBase<DT>& Tau) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const long k = Q.rows(), n = model.n();
  detail::check_samples("q", Q, k, n);
  detail::check_samples("qd", Qd, k, n);
  detail::check_samples("qdd", Qdd, k, n);
  detail::check_samples("tau", Tau, k, n);
  RegressorData<double, N> rd(model, friction);
  const long pb = rd.pb, m = k * n;
  if (m <= pb)
    detail::fail("q", "needs more than " + std::to_string(pb) + " equations (samples x joints) for " +
                          std::to_string(pb) + " base parameters, got " + std::to_string(k) + " x " + std::to_string(n));
  MatrixXd W(m, pb);
  VectorXd y(m);
  for (long s = 0; s < k; ++s) {
    W.middleRows(s * n, n) = base_regressor(model, rd, Q.row(s).transpose(), Qd.row(s).transpose(),
                                            Qdd.row(s).transpose());
    y.segment(s * n, n) = Tau.row(s).transpose();
  }
  const VectorXd scale = W.colwise().norm().transpose().unaryExpr([](double c) { return c > 0 ? c : 1.0; });
  const Eigen::HouseholderQR<MatrixXd> qr(W * scale.cwiseInverse().asDiagonal());
  const MatrixXd R = qr.matrixQR().topRows(pb).template triangularView<Eigen::Upper>();
  const VectorXd z = (qr.householderQ().transpose() * y).head(pb);
  const Eigen::JacobiSVD<MatrixXd> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const VectorXd& sv = svd.singularValues();
  const double tol = double(std::max(m, pb)) * std::numeric_limits<double>::epsilon() * sv(0);
  long rank = 0;
  while (rank < pb && sv(rank) > tol) ++rank;
  Identification r;
  r.names = rd.base_names();
  if (rank < pb) {  // a parameter is unexcited when it has a weight in the null space of W
    const MatrixXd null = svd.matrixV().rightCols(pb - rank);
    std::vector<std::string> unexcited;
    std::string list;
    for (long j = 0; j < pb; ++j)
      if (null.row(j).norm() > 1e-6) {
        unexcited.push_back(r.names[j]);
        list += (list.empty() ? "" : ", ") + r.names[j];
      }
    throw ExcitationError("the excitation does not identify " + list + ": the stacked regressor of the " +
                              std::to_string(k) + " samples has rank " + std::to_string(rank) + " of " +
                              std::to_string(pb) + " (move every joint, with varying velocities and accelerations)",
                          std::move(unexcited));
  }
  const VectorXd inv_s = sv.cwiseInverse();
  r.theta = (svd.matrixV() * inv_s.asDiagonal() * svd.matrixU().transpose() * z).cwiseQuotient(scale);
  const double rss = (y - W * r.theta).squaredNorm();
  r.sigma = std::sqrt(rss / double(m - pb));
  const MatrixXd Vs = scale.cwiseInverse().asDiagonal() * svd.matrixV() * inv_s.asDiagonal();
  r.covariance = r.sigma * r.sigma * Vs * Vs.transpose();
  r.std_error = r.covariance.diagonal().cwiseSqrt();
  r.condition = sv(0) / sv(pb - 1);
  r.samples = k;
  return r;
}

/// The same with the friction entries of the model's own B (Model::friction).
template <int N, typename DQ, typename DQd, typename DQdd, typename DT>
Identification identify(const Model<double, N>& model, const Eigen::MatrixBase<DQ>& Q,
                        const Eigen::MatrixBase<DQd>& Qd, const Eigen::MatrixBase<DQdd>& Qdd,
                        const Eigen::MatrixBase<DT>& Tau) {
  return identify(model, model.friction(), Q, Qd, Qdd, Tau);
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
