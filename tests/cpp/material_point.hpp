// The velocity of a point fixed on a link, by AutoDiff through reference.hpp's link-by-link kinematics: an
// independent route to J_p qd and to the columns of J_p for the contact tests.
#pragma once

#include <cmath>

#include "recursive_common.hpp"
#include "reference.hpp"

namespace ref {

/// d/dt of the material point of link k that is at p when the joints are at q, moving with q + t dir:
/// p(q) = joint_k(q) + R(phi_k(q)) R(phi_k(q0))^T (p - joint_k(q0)). dir = qd gives its velocity, dir = e_j the
/// column j of its Jacobian.
inline Eigen::Vector2d material_rate(const nrplanar::Modeld& model, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& dir, int k, const Eigen::Vector2d& p) {
  using rectest::AD1;
  using std::cos;
  using std::sin;
  const auto qa = rectest::along(q, dir);
  const Eigen::Vector2d jk = joint<double>(model, q, k);
  const double phi = q.head(k + 1).sum();
  const Eigen::Vector2d local(cos(phi) * (p - jk).x() + sin(phi) * (p - jk).y(),
                              -sin(phi) * (p - jk).x() + cos(phi) * (p - jk).y());
  const Vec2<AD1> ja = joint<AD1>(model, qa, k);
  const AD1 pa = angle<AD1>(qa, k);
  return Eigen::Vector2d((ja(0) + cos(pa) * local.x() - sin(pa) * local.y()).derivatives()(0),
                         (ja(1) + sin(pa) * local.x() + cos(pa) * local.y()).derivatives()(0));
}

}  // namespace ref
