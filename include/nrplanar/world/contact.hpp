/// @file world/contact.hpp
/// Compliant contact between the arm and the obstacles of a World (issue 13): for every pair of a touching element
/// and an obstacle, the penetration, the normal, the contact point and its velocity, the Hunt-Crossley normal force,
/// the bristle friction of contact_law.hpp, the generalised force tau_c = J_p^T F, the rate of the tangential
/// states, the energies and the switching functions for CVODE's root finding.
///
/// Elements. Without `links`, one: a ball of radius r at the tip, carried by the last link. With `links`, the n
/// links as capsules of radius r (the last one's end cap holds the tip). Each element meets each obstacle in at
/// most one contact, at its deepest point: pair i = element * obstacles + obstacle, and pair i owns the tangential
/// state z_i (the bristle deflection, dim = pairs in all).
///
/// Geometry of a pair: the element's centre point c (the tip, or the closest point on the link's centre line), the
/// signed distance d of c to the obstacle (point_proximity.hpp, clearance.hpp) with its unit normal n (from the
/// obstacle towards c: the direction the environment pushes), delta = r - d (in contact when > 0), the tangent
/// t = e_z x n, the contact point p = c - d n on the obstacle's boundary. p is a point of link k (the element's)
/// whose velocity is v_p = v_c - phid_k d t (phid_k the absolute rate of link k); deltad = -n . v_c is the exact
/// rate of delta, and v_t = t . v_p the slip velocity. The environment's force on the arm is
/// F = F_n n - f t, applied at p, so tau_c(j) = (p - p_j) x F for the joints j <= k that move link k.
///
/// What is well defined (and what is not):
/// - The tip ball is the contact for pressing and sliding: while its centre stays outside the obstacle (delta < r)
///   the depth is continuously differentiable in q and the normal and contact point move continuously, so F and
///   tau_c are continuous in the state. Inside a polygon (delta > r) the depth stays continuous but the normal is
///   the nearest edge's and jumps on the medial axis. A wall (segment) has no inside: where the centre reaches it
///   the force would flip and push the arm on through, so a wall needs r > 0, and the fourth switching function
///   (`crossing`) has a root wherever the centre crosses the wall's line: on the wall itself (`through`) the wall gave
///   way, or a step jumped clean across the 2 r it occupies; either way the run must stop there. The depth alone
///   could not tell: the distance to a wall is unsigned, and a ball that tunnels through leaves it negative at
///   every step's end.
/// - A link capsule touches at the closest points of clearance.hpp. Where the closest points are unique this is as
///   smooth as the tip; a link parallel to an obstacle's edge has a whole line of closest points, and as it turns
///   through parallel the contact point jumps from one end of the contact to the other: delta and F_n stay
///   continuous, the point of application and so tau_c jump (a line contact is not a point contact). The bristle of
///   the pair keeps its deflection across such a jump. Links are for touching and colliding; press and slide with
///   the tip.
/// - The tangent turns with the normal: on a curved obstacle z is the deflection in the moving tangent, the usual
///   scalar bristle; on a flat wall it is exact.
/// - An element farther than r from the circle around a polygon or a wall is not in contact and is evaluated
///   against that circle: its depth (< 0), normal and gradient are those of the circle, so the queries stay cheap
///   for many links and obstacles; within reach everything is exact.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "contact_law.hpp"
#include "point_proximity.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The state of a contact pair: apart, sticking (the bristle's anchor holds) or slipping (|F_t| = mu F_n).
enum class ContactMode { separated, stick, slip };

/// One element-obstacle pair at the last Contact::compute(). Vectors in the base frame.
template <typename Scalar>
struct ContactPair {
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  int element = 0;   ///< 0 for the tip ball; the link 0..n-1 for capsules
  int link = 0;      ///< the link that carries the element (n - 1 for the tip ball)
  int obstacle = 0;  ///< index in the World
  /// Apart, sticking or slipping at the last compute().
  ContactMode mode = ContactMode::separated;
  Scalar depth = Scalar(0);       ///< delta = r - d [m]: > 0 in contact
  Scalar depth_rate = Scalar(0);  ///< d delta / dt [m/s]
  Vector2 centre = Vector2::Zero();   ///< c, the element's centre point [m]
  Vector2 point = Vector2::Zero();    ///< p = c - d n, the contact point on the obstacle's boundary [m]
  Vector2 normal = Vector2::Zero();   ///< n, unit, from the obstacle towards the arm
  Vector2 tangent = Vector2::Zero();  ///< t = e_z x n
  Scalar slip_velocity = Scalar(0);   ///< v_t = t . v_p [m/s]
  Scalar normal_force = Scalar(0);    ///< F_n >= 0 [N]
  Scalar bound = Scalar(0);           ///< mu F_n [N]
  FrictionState<Scalar> friction;     ///< f, dz/dt, the trial force and stick; F_t = -f
  Vector2 force = Vector2::Zero();    ///< F = F_n n - f t, the environment's force on the arm at p [N]
  Scalar potential = Scalar(0);       ///< V_n + V_t [J]
  Scalar dissipation = Scalar(0);     ///< D_n + D_t >= 0 [W]
  Scalar power = Scalar(0);           ///< F . v_p, the power delivered to the arm [W]
  /// Walls: zero where the element crosses the wall: the signed distance of the tip ball's centre to the wall's line
  /// (its sign tells the side), or a link's signed centre distance (< 0 while its centre line crosses the wall);
  /// 1 for other obstacles [m].
  Scalar crossing = Scalar(1);
  bool through = false;  ///< walls: a root of crossing here is a passage through the wall (see the file comment)
};

/// \brief Compliant contact of an arm with a World: a workspace sized once (the pairs, the tangential states), then
/// allocation-free evaluations at (q, qd, z). See the file comment for the geometry and contact_law.hpp for the laws.
template <typename Scalar, int N = Eigen::Dynamic>
class Contact {
 public:
  /// Its parameters: the normal and friction laws, the element radius, tip ball or links.
  using Params = ContactParams<Scalar>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// The tangential states z, one bristle deflection per pair [m] (dim size()).
  using States = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// Switching functions per pair: onset (delta), the normal force's clamp, stick/slip, a wall's crossing.
  static constexpr int roots_per_pair = 4;

  /// \throws ParameterError naming the field that fails its catalog check, or "radius" when the world has a wall
  ///         and r = 0 (a point cannot press on a wall of zero thickness).
  Contact(const Model<Scalar, N>& model, const World<Scalar>& world, const Params& params = {})
      : model_(model), world_(world), p_((catalog::check(params), params)), data_(model_, Storage::linear),
        elements_(params.links ? model.n() : 1), pairs_(elements_ * world.size()), tau_(Vector::Zero(model.n())),
        phid_(Vector::Zero(model.n())), zd_(States::Zero(pairs_.size())) {
    for (int k = 0; k < world_.size(); ++k)
      if (world_.shape(k) == Shape::segment && !(value_of(p_.radius) > 0))
        detail::fail("radius", "must be > 0 when the world has a wall (obstacle " + std::to_string(k) +
                                   "): a point cannot press on a wall of zero thickness");
    for (int e = 0; e < elements_; ++e)
      for (int o = 0; o < world_.size(); ++o) {
        ContactPair<Scalar>& c = pairs_[e * world_.size() + o];
        c.element = e;
        c.link = p_.links ? e : model.n() - 1;
        c.obstacle = o;
      }
  }

  /// Number of pairs = number of tangential states z (elements x obstacles).
  int size() const { return static_cast<int>(pairs_.size()); }
  /// Number of switching functions, roots_per_pair per pair.
  int roots() const { return roots_per_pair * size(); }

  /// \brief Evaluates every pair at the state (q, qd, z).
  /// \param q [rad], qd [rad/s] (dim n); \param z bristle deflections [m] (dim size())
  /// \return *this: pair(i), tau() [N m] (dim n), zd() [m/s] (dim size()), force(), tip_force() [N], the energies.
  /// \throws ParameterError for wrong sizes or non-finite joint positions (naming them).
  template <typename Dq, typename Dqd, typename Dz>
  const Contact& compute(const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd,
                         const Eigen::MatrixBase<Dz>& z) {
    detail::check_size("z", z.size(), size());
    fast_kinematics(model_, data_, q, qd);
    detail::check_joints(data_);
    Scalar phid(0);
    for (int k = 0; k < model_.n(); ++k) phid_(k) = (phid += qd(k));
    tau_.setZero();
    force_.setZero();
    tip_force_.setZero();
    potential_ = dissipation_ = power_ = Scalar(0);
    for (int i = 0; i < size(); ++i) {
      ContactPair<Scalar>& c = pairs_[i];
      evaluate(c, Scalar(z(i)));
      zd_(i) = c.friction.zd;
      potential_ += c.potential;
      dissipation_ += c.dissipation;
      power_ += c.power;
      if (c.mode == ContactMode::separated) continue;
      force_ += c.force;
      if (c.link == model_.n() - 1) tip_force_ += c.force;
      for (int j = 0; j <= c.link; ++j)
        tau_(j) += detail::cross2(Vector2(c.point - data_.joints.col(j)), c.force);
    }
    return *this;
  }

  /// \brief The switching functions at the last compute(), roots_per_pair per pair, for CVODE's root finding:
  /// g0 = delta (onset > 0, release < 0); g1 = k + lambda deltad in contact, k apart (< 0: the normal force is
  /// clamped at 0); g2 = mu F_n - |f*| in contact, -1 apart (> 0 stick, < 0 slip); g3 = crossing (walls: a root
  /// with pair(i).through set means the element passed through the wall: stop the run; a root without it, the tip
  /// passing a wall's line beyond its ends, is harmless). Each is continuous in the state where it matters (g1 and
  /// g2 jump only at delta = 0 without changing sign, g3 is constant but for walls).
  /// None marks a jump of the state: z and its rate are continuous through every one of them (no re-set of z is
  /// needed at onset, release or a stick/slip change); they mark kinks of the right-hand side, where CVODE should
  /// stop and restart its multistep method, and the events the Result records.
  /// \param g_out output (dim roots()), e.g. an Eigen::Map of CVODE's gout
  template <typename Dg>
  void switching(const Eigen::MatrixBase<Dg>& g_out) const {
    auto& g = const_cast<Eigen::MatrixBase<Dg>&>(g_out);
    detail::check_size("g", g.size(), roots());
    for (int i = 0; i < size(); ++i) {
      const ContactPair<Scalar>& c = pairs_[i];
      const bool touching = value_of(c.depth) > 0;
      g(roots_per_pair * i) = c.depth;
      g(roots_per_pair * i + 1) = touching ? Scalar(p_.stiffness + p_.damping * c.depth_rate) : p_.stiffness;
      g(roots_per_pair * i + 2) = touching ? Scalar(c.bound - abs_(c.friction.trial)) : Scalar(-1);
      g(roots_per_pair * i + 3) = c.crossing;
    }
  }

  /// \brief d delta / dq of pair i at the last compute(): -(c - p_j) x n for the joints j <= link, 0 beyond.
  /// \param i the pair, 0 <= i < size(); \param grad_out output [m/rad] (dim n)
  template <typename Dg>
  void depth_gradient(int i, const Eigen::MatrixBase<Dg>& grad_out) const {
    auto& grad = const_cast<Eigen::MatrixBase<Dg>&>(grad_out);
    detail::check_size("grad", grad.size(), model_.n());
    const ContactPair<Scalar>& c = pair(i);
    grad.setZero();
    for (int j = 0; j <= c.link; ++j) grad(j) = -detail::cross2(Vector2(c.centre - data_.joints.col(j)), c.normal);
  }

  /// Pair i (0 <= i < size()); ParameterError on "pair" otherwise.
  const ContactPair<Scalar>& pair(int i) const {
    if (i < 0 || i >= size())
      detail::fail("pair", "no pair " + std::to_string(i) + " among " + std::to_string(size()));
    return pairs_[i];
  }
  const Vector& tau() const { return tau_; }       ///< sum of J_p^T F over the pairs [N m] (dim n)
  const States& zd() const { return zd_; }         ///< dz/dt [m/s] (dim size())
  const Vector2& force() const { return force_; }  ///< total force of the environment on the arm [N]
  /// Force of the environment on the last link (the tip ball; with links, the last capsule): what a force sensor
  /// at the wrist, the last joint, measures [N].
  const Vector2& tip_force() const { return tip_force_; }
  const Scalar& potential_energy() const { return potential_; }  ///< sum of V_n + V_t [J]
  const Scalar& dissipation() const { return dissipation_; }     ///< sum of D_n + D_t >= 0 [W]
  /// Power delivered to the arm, qd . tau_c = -(d/dt potential_energy + dissipation) [W].
  const Scalar& power() const { return power_; }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): data().joints, x, J of the arm at q.
  const Data<Scalar, N>& data() const { return data_; }

 private:
  static Scalar abs_(const Scalar& x) { return value_of(x) < 0 ? Scalar(-x) : x; }

  /// Centre point, signed distance and normal of pair c: exact within reach, against the circle around a polygon
  /// or wall otherwise.
  Proximity<Scalar> geometry(const ContactPair<Scalar>& c) const {
    const int k = c.obstacle, slot = world_.slot(k);
    const bool tip = !p_.links;
    const detail::Vec2<Scalar> p0 = data_.joints.col(c.link), p1 = data_.joints.col(c.link + 1);
    const auto query = [&](const auto& obstacle) {
      return tip ? proximity(p1, obstacle) : proximity(p0, p1, obstacle, Scalar(0));
    };
    if (world_.shape(k) == Shape::circle) return query(world_.disks()[slot]);
    const detail::Convex<Scalar>& poly = world_.convex()[slot];
    const Proximity<Scalar> reach = query(detail::Disk<Scalar>{poly.centre, poly.reach, poly.id});
    if (value_of(reach.distance) > value_of(p_.radius)) return reach;
    return query(poly);
  }

  /// The wall's crossing function of pair c with centre distance d (see ContactPair::crossing).
  void crossing(ContactPair<Scalar>& c, const Scalar& d) const {
    if (world_.shape(c.obstacle) != Shape::segment) return;
    if (p_.links) {  // the link's centre line crosses the wall while its signed distance is < 0
      c.crossing = d;
      c.through = true;
      return;
    }
    const detail::Convex<Scalar>& wall = world_.convex()[world_.slot(c.obstacle)];
    const Vector2 a = wall.v.col(0), u = wall.u.col(0), along(-u(1), u(0));
    const double s = value_of(Scalar((c.centre - a).dot(along)));
    c.crossing = u.dot(c.centre) - wall.h(0);
    c.through = s >= 0 && s <= value_of(wall.len(0));
  }

  void evaluate(ContactPair<Scalar>& c, const Scalar& z) {
    const Proximity<Scalar> g = geometry(c);
    const Scalar& d = g.distance;
    c.centre = g.link_point;
    c.normal = g.normal;
    c.tangent = Vector2(-g.normal(1), g.normal(0));
    c.point = c.centre - d * c.normal;
    c.depth = p_.radius - d;
    crossing(c, d);
    const Vector2 rel = c.centre - data_.joints.col(c.link);  // v_c = v_{joint k} + phid_k e_z x (c - p_k)
    const Vector2 vc = data_.joints_vel.col(c.link) + phid_(c.link) * Vector2(-rel(1), rel(0));
    c.depth_rate = -c.normal.dot(vc);
    c.slip_velocity = c.tangent.dot(vc) - phid_(c.link) * d;
    const bool touching = value_of(c.depth) > 0;
    c.normal_force = touching ? normal_force(p_, c.depth, c.depth_rate) : Scalar(0);
    c.bound = p_.friction * c.normal_force;
    c.friction = friction(p_, c.bound, z, touching ? c.slip_velocity : Scalar(0));
    c.mode = !touching ? ContactMode::separated : c.friction.stick ? ContactMode::stick : ContactMode::slip;
    c.force = c.normal_force * c.normal - c.friction.force * c.tangent;
    c.potential = normal_potential(p_, c.depth) + tangential_potential(p_, z);
    c.dissipation = normal_dissipation(p_, c.depth, c.depth_rate, c.normal_force) +
                    tangential_dissipation(p_, c.friction, touching ? c.slip_velocity : Scalar(0));
    c.power = touching ? Scalar(-c.normal_force * c.depth_rate - c.friction.force * c.slip_velocity) : Scalar(0);
  }

  Model<Scalar, N> model_;
  World<Scalar> world_;
  Params p_;
  Data<Scalar, N> data_;
  int elements_;
  std::vector<ContactPair<Scalar>> pairs_;
  Vector tau_, phid_;
  States zd_;
  Vector2 force_ = Vector2::Zero(), tip_force_ = Vector2::Zero();
  Scalar potential_ = Scalar(0), dissipation_ = Scalar(0), power_ = Scalar(0);
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
