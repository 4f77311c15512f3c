// Shared pieces of the tests of the recursive algorithms: random models and states, fixed-N copies of a model,
// AutoDiff seeding and a closeness check that also records the worst relative error per label (printed at exit,
// so the measured accuracy can be quoted).
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <nrplanar/model.hpp>

namespace rectest {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
/// One directional derivative: enough for Hdot and for one column of a Jacobian per evaluation.
using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

inline const int sizes[] = {1, 2, 3, 5, 10, 30, 100};

inline VecX uniform(int n, double lo, double hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(lo, hi);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = d(rng);
  return v;
}

/// Random links, a tip load m_load > 0, a random g0 and a random symmetric positive definite friction B.
inline nrplanar::Modeld random_model(int n, std::mt19937& rng) {
  const VecX L = uniform(n, 0.2, 1.5, rng);
  const VecX Lc = L.cwiseProduct(uniform(n, -0.2, 1.1, rng));
  const VecX m = uniform(n, 0.3, 3.0, rng);
  const VecX I = uniform(n, 0.01, 0.4, rng);
  const MatX A = MatX(uniform(n * n, -0.5, 0.5, rng).reshaped(n, n));
  const MatX B = A * A.transpose() / n + 0.05 * MatX::Identity(n, n);
  return nrplanar::Modeld(L, Lc, m, I, B, uniform(1, 0.1, 2.0, rng)(0), uniform(1, -3.0, 15.0, rng)(0));
}

/// The same parameters with the number of joints fixed at compile time.
template <int K>
nrplanar::Model<double, K> fixed(const nrplanar::Modeld& m) {
  return nrplanar::Model<double, K>(m.L(), m.Lc(), m.m(), m.I(), m.B(), m.m_load(), m.g0());
}

/// q + t dir as AutoDiff: the derivative of any result is its directional derivative along dir.
inline Eigen::Matrix<AD1, Eigen::Dynamic, 1> along(const VecX& q, const VecX& dir) {
  Eigen::Matrix<AD1, Eigen::Dynamic, 1> a(q.size());
  for (int i = 0; i < q.size(); ++i) a(i) = AD1(q(i), Eigen::Matrix<double, 1, 1>(dir(i)));
  return a;
}
inline Eigen::Matrix<AD1, Eigen::Dynamic, 1> constant(const VecX& q) { return along(q, VecX::Zero(q.size())); }

template <typename D>
MatX values(const Eigen::MatrixBase<D>& a) {
  MatX r(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) r(i, j) = a(i, j).value();
  return r;
}
template <typename D>
MatX derivatives(const Eigen::MatrixBase<D>& a) {
  MatX r(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) r(i, j) = a(i, j).derivatives()(0);
  return r;
}

/// Worst relative errors seen per label, printed when the test program ends.
struct Worst {
  std::map<std::string, double> err;
  ~Worst() {
    for (const auto& [label, e] : err) std::printf("worst relative error %-55s %.2e\n", label.c_str(), e);
  }
};
inline Worst& worst() {
  static Worst w;
  return w;
}

/// Records the error err under label (printed at exit) and returns err <= tol.
inline bool within(const std::string& label, double err, double tol) {
  double& w = worst().err[label];
  w = std::max(w, err);
  return err <= tol;
}

/// max |a - b| / max(|b|, floor): a norm-wise relative error against the reference b.
template <typename DA, typename DB>
double rel_err(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b, double floor = 1e-300) {
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return diff / std::max(b.cwiseAbs().maxCoeff(), floor);
}

/// True when a and b agree to tol relative; records the error under label.
template <typename DA, typename DB>
bool close(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b, double tol, const std::string& label,
           double floor = 1e-300) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  const double e = rel_err(a, b, floor);
  double& w = worst().err[label];
  w = std::max(w, e);
  return e <= tol;
}

}  // namespace rectest
