// The one test harness of tests/cpp: random arms and states, the (Scalar, N) cases of the templated suites and their
// tolerance rule, AutoDiff seeding, the comparisons (recording the worst error per label, printed at exit, so the
// measured accuracy can be quoted), the independent reference routes (the arm written out link by link from first
// principles: positions as sums of link vectors, energies from centre-of-mass velocities; nothing here calls the
// library's algorithms, so agreement with them is evidence, not an echo), and short ways to fill the catalog's
// parameter structs. The checks of the templated suites are plain functions on double matrices, so that each
// (Scalar, N) case instantiates the library's code and little of Catch's.
#pragma once

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <nrplanar/control.hpp>
#include <nrplanar/model.hpp>
#include <nrplanar/task.hpp>

namespace harness {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;
using Points = Eigen::Matrix<double, 2, Eigen::Dynamic>;
/// One directional derivative: enough for Hdot and for one column of a Jacobian per evaluation.
using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

/// The sizes of the dynamic-N sweeps.
inline const int sizes[] = {1, 2, 3, 5, 10, 30, 100};

// ---- the (Scalar, N) cases -------------------------------------------------------------------------------------

/// One (Scalar, N) combination of a templated suite: N joints fixed at compile time, or Eigen::Dynamic.
template <typename S, int N_>
struct Case {
  using Scalar = S;
  static constexpr int N = N_;
};
/// Every case of the templated suites: N in {1, 2, 3, 5, 10, 30, Dynamic} x Scalar in {double, float}.
using Cases = std::tuple<Case<double, 1>, Case<double, 2>, Case<double, 3>, Case<double, 5>, Case<double, 10>,
                         Case<double, 30>, Case<double, Eigen::Dynamic>, Case<float, 1>, Case<float, 2>,
                         Case<float, 3>, Case<float, 5>, Case<float, 10>, Case<float, 30>,
                         Case<float, Eigen::Dynamic>>;

/// The numbers of joints a case runs: N itself, or for Dynamic the given sweep.
template <int N>
std::vector<int> case_sizes(std::vector<int> dynamic) {
  return N == Eigen::Dynamic ? dynamic : std::vector<int>{N};
}

/// Machine epsilon of S, as a double.
template <typename S>
constexpr double eps() {
  return double(std::numeric_limits<S>::epsilon());
}

/// The one tolerance rule: a result computed in S, compared (relative, see close) with a double reference route,
/// may differ by 32 eps_S times `growth`, the factor by which the computation can amplify rounding (the number of
/// joints for the recursions, times cond(H) for a solve). For double this is 7e-15 growth, for float 3.8e-6 growth.
template <typename S>
double tol(double growth) {
  return 32.0 * growth * eps<S>();
}

// ---- random arms and states ------------------------------------------------------------------------------------

VecX uniform(int n, double lo, double hi, std::mt19937& rng);

VecX random_vector(int n, std::mt19937& rng, double scale = 3.0);

/// A random arm with every parameter exercised: links with centres of mass also behind the joint, a tip load
/// m_load > 0, a random g0 (also upwards) and a random symmetric positive definite friction B. Without extras: no
/// friction, no load, standard gravity.
nrplanar::Modeld random_model(int n, std::mt19937& rng, bool with_extras = true);

/// v rounded to Scalar S and back: a double reference route fed with these inputs sees exactly what the route in S
/// sees, so their difference is the rounding of S's arithmetic alone.
template <typename S>
VecX rounded(const VecX& v) {
  return v.cast<S>().template cast<double>();
}
/// The model's parameters rounded to Scalar S and back (see rounded).
template <typename S>
nrplanar::Modeld rounded(const nrplanar::Modeld& m) {
  return m.cast<S>().template cast<double>();
}

/// The same parameters in Scalar S with the number of joints N fixed at compile time (or Dynamic).
template <typename S, int N>
nrplanar::Model<S, N> as(const nrplanar::Modeld& m) {
  return nrplanar::Model<S, N>(m.L().cast<S>(), m.Lc().cast<S>(), m.m().cast<S>(), m.I().cast<S>(),
                               m.B().cast<S>(), S(m.m_load()), S(m.g0()));
}
/// The arm of one (Scalar, N) case: a random model rounded to S (see rounded), in double and as Model<S, N>, with a
/// Data<S, N> on the heap (for N = 30 it is too large for the stack).
template <typename S, int N>
struct CaseArm {
  nrplanar::Modeld model;
  nrplanar::Model<S, N> smodel;
  std::unique_ptr<nrplanar::Data<S, N>> sdata;
  CaseArm(int n, std::mt19937& rng)
      : model(rounded<S>(random_model(n, rng))), smodel(as<S, N>(model)),
        sdata(std::make_unique<nrplanar::Data<S, N>>(smodel)) {}
};

/// The same parameters, in double, with N fixed at compile time.
template <int K>
nrplanar::Model<double, K> fixed(const nrplanar::Modeld& m) {
  return as<double, K>(m);
}

/// The condition number |H| |H^-1| (2-norm) of a symmetric positive definite H: the growth of rounding in a solve.
double cond(const MatX& H);

/// max |H qdd| + max |h| + max |B qd| + max |g| of dynmodel's terms in `ref` (dynmodel at q, qd): the scale of the
/// rounding in tau = H qdd + h + B qd + g, which the cancellation in tau can make much larger than |tau| itself.
double terms(const nrplanar::Modeld& model, const nrplanar::Data<double>& ref, const VecX& qd, const VecX& qdd);

// ---- AutoDiff --------------------------------------------------------------------------------------------------

/// q + t dir as AutoDiff: the derivative of any result is its directional derivative along dir.
Eigen::Matrix<AD1, Eigen::Dynamic, 1> along(const VecX& q, const VecX& dir);
Eigen::Matrix<AD1, Eigen::Dynamic, 1> constant(const VecX& q);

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

// ---- comparisons -----------------------------------------------------------------------------------------------

/// Worst relative errors seen per label, printed when the test program ends.
struct Worst {
  std::map<std::string, double> err;
  ~Worst() {
    for (const auto& [label, e] : err) std::printf("worst relative error %-55s %.2e\n", label.c_str(), e);
  }
};
Worst& worst();

/// Records the error err under label (printed at exit) and returns err <= tol.
bool within(const std::string& label, double err, double tol);

/// max |a - b| / max(|b|, floor): a norm-wise relative error against the reference b.
template <typename DA, typename DB>
double rel_err(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b, double floor = 1e-300) {
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return diff / std::max(b.cwiseAbs().maxCoeff(), floor);
}

/// True when a and b agree to tol relative (norm-wise, see rel_err); records the error under label.
template <typename DA, typename DB>
bool close(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b, double tol, const std::string& label,
           double floor = 1e-300) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  return within(label, rel_err(a, b, floor), tol);
}

/// |a - b| <= tol (1 + |b|) entry by entry: a relative tolerance that stays meaningful near zero.
template <typename A, typename B>
bool close_each(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  return ((a - b).array().abs() <= tol * (1.0 + b.array().abs())).all();
}

/// "double" or "float", for the labels of the recorded errors.
template <typename S>
const char* scalar_name() {
  return std::is_same_v<S, float> ? "float" : "double";
}

/// For double with N fixed (`fixed_double`): `got` equals the dynamic-N result `dyn` bit for bit (a fixed N changes
/// no arithmetic).
void check_bits(bool fixed_double, const MatX& got, const MatX& dyn);
template <typename S, int N>
void check_bits(const MatX& got, const MatX& dyn) {
  check_bits(std::is_same_v<S, double> && N != Eigen::Dynamic, got, dyn);
}

/// The checks of one case: `got` within `tol` of the double reference route `ref` (norm-wise relative, floor as in
/// rel_err; recorded under `label`), and check_bits against the dynamic-N result `dyn`.
void check_case(const std::string& label, double tol, bool fixed_double, const MatX& got, const MatX& dyn,
                const MatX& ref, double floor);
/// check_case for the (Scalar, N) case <S, N>: `got` computed in S with N joints and cast to double, within
/// tol<S>(growth) of `ref`, recorded under "<what> <scalar>".
template <typename S, int N>
void check_case(const std::string& what, const MatX& got, const MatX& dyn, const MatX& ref, double growth,
                double floor = 1e-300) {
  check_case(what + " " + scalar_name<S>(), tol<S>(growth), std::is_same_v<S, double> && N != Eigen::Dynamic, got,
             dyn, ref, floor);
}

// ---- reference routes ------------------------------------------------------------------------------------------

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

/// d/dt of the material point of link k that is at p when the joints are at q, moving with q + t dir, by AutoDiff
/// through the link-by-link kinematics above: p(q) = joint_k(q) + R(phi_k(q)) R(phi_k(q0))^T (p - joint_k(q0)).
/// dir = qd gives its velocity (an independent route to J_p qd), dir = e_j the column j of its Jacobian.
Eigen::Vector2d material_rate(const nrplanar::Modeld& model, const VecX& q, const VecX& dir, int k,
                              const Eigen::Vector2d& p);

// ---- the catalog's parameter structs, filled briefly -----------------------------------------------------------

/// A task-space controller's parameters with the gains kp, kv, the rest at their defaults.
template <typename P>
P gains(double kp, double kv) {
  P p;
  p.Kp = kp;
  p.Kv = kv;
  return p;
}

/// PD + gravity or computed torque to q_ref with the gains kp and kd (Kd or Kv).
template <typename P>
P joint_gains(const VecX& q_ref, double kp, double kd) {
  P p;
  p.q_ref = q_ref;
  p.Kp = kp;
  if constexpr (std::is_same_v<P, nrplanar::PdGravityParams<double>>) p.Kd = kd;
  else p.Kv = kd;
  return p;
}

// The tasks, briefly. Templates on the scalar (double by default), so that a test program compiles only the tasks
// it builds: as inline functions every program including this header would compile all four.

template <typename S = double>
nrplanar::LineTask<S> line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double T, double t0 = 0.0) {
  nrplanar::LineParams<S> p;
  p.x0 = a;
  p.x1 = b;
  p.T = T;
  p.t0 = t0;
  return nrplanar::LineTask<S>(p);
}

template <typename S = double>
nrplanar::CircleTask<S> circle(const Eigen::Vector2d& c, double radius, double omega, double theta0 = 0.0) {
  nrplanar::CircleParams<S> p;
  p.center = c;
  p.radius = radius;
  p.omega = omega;
  p.theta0 = theta0;
  return nrplanar::CircleTask<S>(p);
}

template <typename S = double>
nrplanar::SplinePathTask<S> path(const Points& P, double v, double ramp, double t0 = 0.0) {
  nrplanar::SplinePathParams<S> p;
  p.points = P;
  p.v = v;
  p.t_ramp = ramp;
  p.t0 = t0;
  return nrplanar::SplinePathTask<S>(p);
}

template <typename S = double>
nrplanar::PointTask<S> point(const Eigen::Vector2d& x) {
  nrplanar::PointParams<S> p;
  p.x = x;
  return nrplanar::PointTask<S>(p);
}

}  // namespace harness
