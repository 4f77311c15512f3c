// The harness's functions that need no template parameter, compiled once into the library every test program links
// (tests/cpp/CMakeLists.txt) instead of in each program: random arms, AutoDiff seeding, the recorded comparisons and
// the material-point reference route. Their documentation is at their declarations in harness.hpp.
#include "harness.hpp"

namespace harness {

VecX uniform(int n, double lo, double hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(lo, hi);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = d(rng);
  return v;
}

VecX random_vector(int n, std::mt19937& rng, double scale) { return uniform(n, -scale, scale, rng); }

nrplanar::Modeld random_model(int n, std::mt19937& rng, bool with_extras) {
  const VecX L = uniform(n, 0.2, 1.5, rng);
  const VecX Lc = L.cwiseProduct(uniform(n, -0.2, 1.1, rng));
  const VecX m = uniform(n, 0.3, 3.0, rng);
  const VecX I = uniform(n, 0.01, 0.4, rng);
  if (!with_extras) return nrplanar::Modeld(L, Lc, m, I, MatX::Zero(n, n), 0.0, 9.81);
  const MatX A = MatX(uniform(n * n, -0.5, 0.5, rng).reshaped(n, n));
  const MatX B = A * A.transpose() / n + 0.05 * MatX::Identity(n, n);
  return nrplanar::Modeld(L, Lc, m, I, B, uniform(1, 0.1, 2.0, rng)(0), uniform(1, -3.0, 15.0, rng)(0));
}

double cond(const MatX& H) {

  const VecX lambda = Eigen::SelfAdjointEigenSolver<MatX>(MatX(H), Eigen::EigenvaluesOnly).eigenvalues();
  return lambda.maxCoeff() / lambda.minCoeff();
}

double terms(const nrplanar::Modeld& model, const nrplanar::Data<double>& ref, const VecX& qd,
                    const VecX& qdd) {
  return VecX(ref.H * qdd).cwiseAbs().maxCoeff() + ref.h.cwiseAbs().maxCoeff() +
         VecX(model.B() * qd).cwiseAbs().maxCoeff() + ref.g.cwiseAbs().maxCoeff();
}

Eigen::Matrix<AD1, Eigen::Dynamic, 1> along(const VecX& q, const VecX& dir) {
  Eigen::Matrix<AD1, Eigen::Dynamic, 1> a(q.size());
  for (int i = 0; i < q.size(); ++i) a(i) = AD1(q(i), Eigen::Matrix<double, 1, 1>(dir(i)));
  return a;
}

Eigen::Matrix<AD1, Eigen::Dynamic, 1> constant(const VecX& q) { return along(q, VecX::Zero(q.size())); }

Worst& worst() {
  static Worst w;
  return w;
}

bool within(const std::string& label, double err, double tol) {
  double& w = worst().err[label];
  w = std::max(w, err);
  return err <= tol;
}

void check_bits(bool fixed_double, const MatX& got, const MatX& dyn) {
  if (fixed_double) CHECK(got == dyn);
}

void check_case(const std::string& label, double tol, bool fixed_double, const MatX& got, const MatX& dyn,
                       const MatX& ref, double floor) {
  CHECK(close(got, ref, tol, label, floor));
  check_bits(fixed_double, got, dyn);
}

Eigen::Vector2d material_rate(const nrplanar::Modeld& model, const VecX& q, const VecX& dir, int k,
                                     const Eigen::Vector2d& p) {
  using std::cos;
  using std::sin;
  const auto qa = along(q, dir);
  const Eigen::Vector2d jk = joint<double>(model, q, k);
  const double phi = q.head(k + 1).sum();
  const Eigen::Vector2d local(cos(phi) * (p - jk).x() + sin(phi) * (p - jk).y(),
                              -sin(phi) * (p - jk).x() + cos(phi) * (p - jk).y());
  const Vec2<AD1> ja = joint<AD1>(model, qa, k);
  const AD1 pa = angle<AD1>(qa, k);
  return Eigen::Vector2d((ja(0) + cos(pa) * local.x() - sin(pa) * local.y()).derivatives()(0),
                         (ja(1) + sin(pa) * local.x() + cos(pa) * local.y()).derivatives()(0));
}

}  // namespace harness
