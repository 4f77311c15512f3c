// Independent reference routes for the tests: the arm written out link by link from first principles
// (positions as sums of link vectors, energies from centre-of-mass velocities), plus random models and states.
// Nothing here calls the library's algorithms, so agreement with them is evidence, not an echo.
#pragma once

#include <Eigen/Dense>
#include <random>

#include <nrplanar/model.hpp>

namespace ref {

template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

/// Absolute angle of link i: the sum of the first i+1 joint angles.
template <typename S, typename Q>
S angle(const Q& q, int i) {
  S phi(0);
  for (int k = 0; k <= i; ++k) phi += q(k);
  return phi;
}

/// Position of joint i (i = n gives the tip): the sum of the link vectors before it.
template <typename S, typename M, typename Q>
Vec2<S> joint(const M& model, const Q& q, int i) {
  using std::cos;
  using std::sin;
  Vec2<S> p = Vec2<S>::Zero();
  for (int k = 0; k < i; ++k) {
    const S phi = angle<S>(q, k);
    p += model.L()(k) * Vec2<S>(cos(phi), sin(phi));
  }
  return p;
}

/// Centre of mass of link i.
template <typename S, typename M, typename Q>
Vec2<S> com(const M& model, const Q& q, int i) {
  using std::cos;
  using std::sin;
  const S phi = angle<S>(q, i);
  return joint<S>(model, q, i) + model.Lc()(i) * Vec2<S>(cos(phi), sin(phi));
}

/// Velocity of the point at distance `along` on link i, differentiated by hand: each link k before it turns at
/// phidot_k and moves the point by phidot_k e_z x (link vector k).
template <typename S, typename M, typename Q, typename Qd>
Vec2<S> point_velocity(const M& model, const Q& q, const Qd& qd, int i, double along) {
  using std::cos;
  using std::sin;
  Vec2<S> v = Vec2<S>::Zero();
  for (int k = 0; k <= i; ++k) {
    const S phi = angle<S>(q, k), phid = angle<S>(qd, k);
    const double len = (k < i) ? model.L()(k) : along;
    v += phid * len * Vec2<S>(-sin(phi), cos(phi));
  }
  return v;
}

/// Kinetic energy summed link by link: 1/2 m |v_c|^2 + 1/2 I phidot^2, plus the tip load.
template <typename S, typename M, typename Q, typename Qd>
S kinetic_energy(const M& model, const Q& q, const Qd& qd) {
  const int n = model.n();
  S T(0);
  for (int i = 0; i < n; ++i) {
    const Vec2<S> v = point_velocity<S>(model, q, qd, i, model.Lc()(i));
    const S phid = angle<S>(qd, i);
    T += 0.5 * model.m()(i) * v.squaredNorm() + 0.5 * model.I()(i) * phid * phid;
  }
  const Vec2<S> vt = point_velocity<S>(model, q, qd, n - 1, model.L()(n - 1));
  return T + 0.5 * model.m_load() * vt.squaredNorm();
}

/// Potential energy with gravity g0 along -y.
template <typename S, typename M, typename Q>
S potential_energy(const M& model, const Q& q) {
  const int n = model.n();
  S V(0);
  for (int i = 0; i < n; ++i) V += model.g0() * model.m()(i) * com<S>(model, q, i)(1);
  return V + model.g0() * model.m_load() * joint<S>(model, q, n)(1);
}

/// The model on AutoDiffScalar<VectorXd> with every parameter's derivative a zero vector of `nvars` entries:
/// Eigen's AutoDiff needs derivative vectors of one size throughout (an empty one mixed into an expression with a
/// sized one trips its size assertion), and a plain cast leaves them empty.
template <typename AD>
nrplanar::Model<AD> coherent_cast(const nrplanar::Modeld& m, int nvars) {
  const auto lift = [&](double v) { return AD(v, Eigen::VectorXd::Zero(nvars)); };
  const Vec<AD> L = m.L().unaryExpr(lift), Lc = m.Lc().unaryExpr(lift), mass = m.m().unaryExpr(lift),
                I = m.I().unaryExpr(lift);
  const Eigen::Matrix<AD, Eigen::Dynamic, Eigen::Dynamic> B = m.B().unaryExpr(lift);
  return nrplanar::Model<AD>(L, Lc, mass, I, B, lift(m.m_load()), lift(m.g0()));
}

/// A random arm with every parameter exercised: friction (symmetric positive definite), load, gravity.
inline nrplanar::Modeld random_model(int n, std::mt19937& rng, bool with_extras = true) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd L(n), Lc(n), m(n), I(n);
  for (int i = 0; i < n; ++i) {
    L(i) = 0.2 + 1.3 * u(rng);
    Lc(i) = L(i) * (-0.1 + 1.1 * u(rng));
    m(i) = 0.1 + 4.9 * u(rng);
    I(i) = 0.001 + 0.5 * u(rng);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return u(rng) - 0.5; });
  const Eigen::MatrixXd B = with_extras ? Eigen::MatrixXd(A * A.transpose()) : Eigen::MatrixXd::Zero(n, n);
  const double m_load = with_extras ? 2.0 * u(rng) : 0.0;
  const double g0 = with_extras ? 5.0 + 10.0 * u(rng) : 9.81;
  return nrplanar::Modeld(L, Lc, m, I, B, m_load, g0);
}

inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale = 3.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
}

/// |a - b| <= tol (1 + |b|) entrywise: a relative tolerance that stays meaningful near zero.
template <typename A, typename B>
bool close(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  return ((a - b).array().abs() <= tol * (1.0 + b.array().abs())).all();
}

}  // namespace ref
