// The routes that the fast recursive algorithms replaced (nrplanar up to commit 61b54f6), kept as test oracles:
// libm's sin and cos per joint, the spatial RNEA with I a + v x* I v, the ABA with its articulated inertias
// stored per link and divisions in passes 2 and 3, the CRBA that walks each F_i down the chain by itself with the
// double-angle congruences, one tangent RNEA pass per column of the derivatives, and the forward-dynamics
// derivatives through a Cholesky factorisation of H. Plain double, dynamic size, self-contained apart from
// Model and the unchanged planar cross products of spatial.hpp.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <utility>
#include <vector>

#include <nrplanar/spatial.hpp>

namespace previous {

using nrplanar::Modeld;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using nrplanar::detail::cross_axis;
using nrplanar::detail::cross_force;
using nrplanar::detail::LinkInertia;

/// X_i with the congruences as they were (double-angle form).
struct Transform {
  double c, s, d;
  Vec3 apply(const Vec3& m) const {
    const double y = m(2) + d * m(0);
    return Vec3(m(0), c * m(1) + s * y, c * y - s * m(1));
  }
  Vec3 apply_transpose(const Vec3& f) const {
    const double fx = c * f(1) - s * f(2), fy = s * f(1) + c * f(2);
    return Vec3(f(0) + d * fy, fx, fy);
  }
  Mat3 congruence_symmetric(const Mat3& A) const {
    const double c2 = c * c - s * s, s2 = 2 * c * s;
    const double mean = 0.5 * (A(1, 1) + A(2, 2)), half = 0.5 * (A(1, 1) - A(2, 2));
    const double t = half * c2 - A(2, 1) * s2;
    const double m11 = mean + t, m22 = mean - t, m12 = half * s2 + A(2, 1) * c2;
    const double r1 = c * A(0, 1) - s * A(0, 2), r2 = s * A(0, 1) + c * A(0, 2);
    const double m02 = r2 + d * m22, m01 = r1 + d * m12, m00 = A(0, 0) + d * (r2 + m02);
    Mat3 C;
    C << m00, m01, m02, m01, m11, m12, m02, m12, m22;
    return C;
  }
  Mat3 congruence_projected(double a, double b, double e) const {
    const double c2 = c * c - s * s, s2 = 2 * c * s;
    const double mean = 0.5 * (a + e), half = 0.5 * (a - e), t = half * c2 - b * s2;
    const double m11 = mean + t, m22 = mean - t, m12 = half * s2 + b * c2, dm12 = d * m12, dm22 = d * m22;
    Mat3 C;
    C << d * dm22, dm12, dm22, dm12, m11, m12, dm22, m12, m22;
    return C;
  }
};

/// The joints' transforms from libm's sin and cos, and the link inertias with J = I + m lc^2.
struct Chain {
  std::vector<Transform> X;
  std::vector<LinkInertia<double>> I;
  Chain(const Modeld& model, const VecX& q) {
    const int n = model.n();
    for (int i = 0; i < n; ++i) {
      X.push_back({std::cos(q(i)), std::sin(q(i)), i > 0 ? model.L()(i - 1) : 0.0});
      const double m = model.m()(i), lc = model.Lc()(i);
      LinkInertia<double> li{m, m * lc, model.I()(i) + m * lc * lc};
      if (i == n - 1) {
        const double ml = model.m_load(), l = model.L()(i);
        li.m += ml;
        li.h += ml * l;
        li.J += ml * l * l;
      }
      I.push_back(li);
    }
  }
};

/// The RNEA's state after both passes: v, a, and the joint forces f.
struct RneaState {
  Eigen::Matrix3Xd v, a, f;
  VecX tau;
};

inline RneaState rnea_state(const Modeld& model, const Chain& ch, const VecX& qd, const VecX& qdd) {
  const int n = model.n();
  RneaState r{Eigen::Matrix3Xd(3, n), Eigen::Matrix3Xd(3, n), Eigen::Matrix3Xd(3, n), VecX(n)};
  Vec3 v = Vec3::Zero(), a(0, 0, model.g0());
  for (int i = 0; i < n; ++i) {
    v = ch.X[i].apply(v);
    v(0) += qd(i);
    a = ch.X[i].apply(a) + qd(i) * cross_axis(v);
    a(0) += qdd(i);
    r.v.col(i) = v;
    r.a.col(i) = a;
    r.f.col(i) = ch.I[i] * a + cross_force(v, ch.I[i] * v);
  }
  for (int i = n - 1; i >= 0; --i) {
    r.tau(i) = r.f(0, i);
    if (i > 0) r.f.col(i - 1) += ch.X[i].apply_transpose(r.f.col(i));
  }
  return r;
}

/// tau = H qdd + h + B qd + g.
inline VecX rnea(const Modeld& model, const VecX& q, const VecX& qd, const VecX& qdd) {
  return rnea_state(model, Chain(model, q), qd, qdd).tau + model.B() * qd;
}

/// qdd by the ABA with IA and pA stored per link.
inline VecX aba(const Modeld& model, const VecX& q, const VecX& qd, const VecX& tau) {
  const int n = model.n();
  const Chain ch(model, q);
  Eigen::Matrix3Xd c(3, n), pA(3, n);
  std::vector<Mat3> IA(n);
  VecX u = tau - model.B() * qd, qdd(n);
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    v = ch.X[i].apply(v);
    v(0) += qd(i);
    c.col(i) = qd(i) * cross_axis(v);
    IA[i] = ch.I[i].matrix();
    pA.col(i) = cross_force(v, ch.I[i] * v);
  }
  for (int i = n - 1; i >= 0; --i) {
    u(i) -= pA(0, i);
    if (i == 0) break;
    const Mat3& A = IA[i];
    const double u1 = A(1, 0) / A(0, 0), u2 = A(2, 0) / A(0, 0);
    const double a = A(1, 1) - u1 * A(1, 0), b = A(2, 1) - u1 * A(2, 0), e = A(2, 2) - u2 * A(2, 0);
    const Vec3 pa(pA(0, i) + u(i), pA(1, i) + a * c(1, i) + b * c(2, i) + u1 * u(i),
                  pA(2, i) + b * c(1, i) + e * c(2, i) + u2 * u(i));
    IA[i - 1] += ch.X[i].congruence_projected(a, b, e);
    pA.col(i - 1) += ch.X[i].apply_transpose(pa);
  }
  Vec3 a(0, 0, model.g0());
  for (int i = 0; i < n; ++i) {
    a = ch.X[i].apply(a) + c.col(i);
    const Vec3 U = IA[i].col(0);
    qdd(i) = (u(i) - U.dot(a)) / U(0);
    a(0) += qdd(i);
  }
  return qdd;
}

/// H by the CRBA, each F_i walked down the chain on its own.
inline MatX crba(const Modeld& model, const VecX& q) {
  const int n = model.n();
  const Chain ch(model, q);
  MatX H(n, n);
  Mat3 Ic = Mat3::Zero();
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) Ic = ch.X[i + 1].congruence_symmetric(Ic);
    ch.I[i].add_to(Ic);
    Vec3 F = Ic.col(0);
    H(i, i) = F(0);
    for (int j = i; j > 0; --j) {
      F = ch.X[j].apply_transpose(F);
      H(i, j - 1) = H(j - 1, i) = F(0);
    }
  }
  return H;
}

/// One column of d tau / d(q or qd) by a tangent pass of the RNEA along a direction that first acts at joint j.
inline void tangent(const Modeld& model, const Chain& ch, const RneaState& r, const VecX& qd, int j, Vec3 dv, Vec3 da,
                    const Vec3& dF, Eigen::Ref<VecX> col) {
  const int n = model.n();
  Eigen::Matrix3Xd df(3, n);
  for (int i = j; i < n; ++i) {
    if (i > j) {
      dv = ch.X[i].apply(dv);
      da = ch.X[i].apply(da) + qd(i) * cross_axis(dv);
    }
    const Vec3 vi = r.v.col(i);
    df.col(i) = ch.I[i] * da + cross_force(dv, ch.I[i] * vi) + cross_force(vi, ch.I[i] * dv);
  }
  for (int i = n - 1; i > j; --i) {
    col(i) = df(0, i);
    df.col(i - 1) += ch.X[i].apply_transpose(df.col(i));
  }
  col(j) = df(0, j);
  Vec3 F = df.col(j) + dF;
  for (int i = j; i > 0; --i) {
    F = ch.X[i].apply_transpose(F);
    col(i - 1) = F(0);
  }
}

/// d tau / dq and d tau / dqd, 2n tangent passes.
inline std::pair<MatX, MatX> rnea_derivatives(const Modeld& model, const VecX& q, const VecX& qd, const VecX& qdd) {
  const int n = model.n();
  const Chain ch(model, q);
  const RneaState r = rnea_state(model, ch, qd, qdd);
  MatX dq(n, n), dqd(n, n);
  for (int j = 0; j < n; ++j) {
    tangent(model, ch, r, qd, j, cross_axis(Vec3(r.v.col(j))), cross_axis(Vec3(r.a.col(j))),
            nrplanar::detail::axis_cross_force(Vec3(r.f.col(j))), dq.col(j));
    tangent(model, ch, r, qd, j, Vec3(1, 0, 0), cross_axis(Vec3(r.v.col(j))), Vec3::Zero(), dqd.col(j));
  }
  return {dq, dqd + model.B()};
}

/// d qdd / dq, d qdd / dqd and H^-1 through a Cholesky factorisation of H = crba.
struct AbaDerivatives {
  MatX dq, dqd, Minv;
};
inline AbaDerivatives aba_derivatives(const Modeld& model, const VecX& q, const VecX& qd, const VecX& tau) {
  const VecX qdd = aba(model, q, qd, tau);
  const auto [dq, dqd] = rnea_derivatives(model, q, qd, qdd);
  const Eigen::LLT<MatX> llt(crba(model, q));
  const int n = model.n();
  return {-llt.solve(dq), -llt.solve(dqd), llt.solve(MatX::Identity(n, n))};
}

}  // namespace previous
