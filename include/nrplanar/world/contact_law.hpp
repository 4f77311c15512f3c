/// @file world/contact_law.hpp
/// The constitutive laws of a compliant contact (issue 13): the normal force of Hunt & Crossley (1975), a spring-
/// damper that never pulls, and Coulomb friction through an elastic bristle with a slip rule, with their stored
/// energies and dissipated powers. Scalar functions of the penetration, the bristle and the contact point's
/// velocity; contact.hpp finds these for an arm and a World.
///
/// Normal (delta >= 0 the penetration, deltad its rate):
///   F_n = max(0, k delta^p + lambda delta^p deltad) = delta^p max(0, k + lambda deltad)          (Hunt & Crossley)
/// Both terms carry delta^p, so F_n -> 0 as delta -> 0 whatever the approach speed: the force is continuous at
/// onset and release (a Kelvin-Voigt k delta + c deltad would jump to c deltad at impact); the clamp keeps a fast
/// withdrawal (deltad < -k/lambda) from pulling the arm back.
///
/// Tangential (z the bristle deflection along the tangent, v_t the contact point's slip velocity): a spring k_t and
/// a dashpot c_t in parallel (the bristle) in series with a Coulomb slider that holds up to mu F_n. The force the
/// bristle would carry if the slider held is the trial force f* = k_t z + c_t v_t; then
///   stick, |f*| <  mu F_n:  f = f*,               zd = v_t               (the anchor does not move: no creep)
///   slip,  |f*| >= mu F_n:  f = mu F_n sgn(f*),    zd = (f - k_t z) / c_t  (the slider carries exactly mu F_n)
/// and the environment pushes the arm with F_t = -f along the tangent. Both branches give the same f and zd on
/// |f*| = mu F_n, so force and zd are continuous (their derivatives are not: a switching function); with F_n = 0
/// the bristle relaxes freely, zd = -k_t z / c_t, so it is unloaded before the next touch. The slip rule needs no
/// rate of F_n (c_t > 0 makes the slider's rate explicit), so the state derivative is a function of (q, qd, z)
/// alone. Structure of the elasto-plastic models (Dupont, Hayward, Armstrong & Altpeter 2002: exact stick below
/// the breakaway force, no drift) with LuGre's bristle damping (Canudas de Wit, Olsson, Astrom & Lischinsky 1995).
///
/// Energy: V_n = k delta^(p+1) / (p+1) and V_t = k_t z^2 / 2 are stored; the power the contact delivers to the arm
/// is P = -F_n deltad - f v_t = -(dV_n/dt + dV_t/dt) - (D_n + D_t) with the dissipated powers
///   D_n = (F_n - k delta^p) deltad >= 0,    D_t = f (v_t - zd) + c_t zd^2 >= 0
/// (D_n = lambda delta^p deltad^2 unless clamped; f (v_t - zd) = mu F_n |v_t - zd| is the slider's work): the
/// contact is passive.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>

#include "../catalog.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of a compliant contact between the arm and the obstacles (a catalog kind: Contact in Python, the
/// [contact] section of a run file). The defaults suit an arm of about 1 kg effective mass pressing a wall at
/// ~10 N: 1 mm penetration, a normal and a tangential mode near 16 Hz damped at about half critical, a stick band
/// of 0.3 mm, a tool ball of 1 cm radius (a wall holds up to k radius^p = 100 N).
template <typename Scalar>
struct ContactParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "contact", "Contact",
      "Compliant contact of the tip (a ball of radius radius) or of every link (capsules) with the obstacles: "
      "Hunt-Crossley normal force F_n = delta^p max(0, k + lambda deltad), never pulling, and Coulomb friction "
      "through an elastic bristle that sticks while |k_t z + c_t v_t| < mu F_n and slides with |F_t| = mu F_n."};
  Scalar stiffness = Scalar(1e4);              ///< k [N/m^p] > 0
  Scalar damping = Scalar(1e5);                ///< lambda [N s/m^(p+1)] >= 0
  Scalar friction = Scalar(0.3);               ///< mu >= 0
  Scalar exponent = Scalar(1);                 ///< p >= 1
  Scalar tangential_stiffness = Scalar(1e4);   ///< k_t [N/m] > 0
  Scalar tangential_damping = Scalar(100);     ///< c_t [N s/m] > 0
  Scalar radius = Scalar(0.01);                ///< r [m] >= 0
  bool links = false;                          ///< every link a capsule of radius r, not only the tip

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(stiffness, "N/m^p", "normal stiffness k of F_n = delta^p (k + lambda deltad)",
                       catalog::positive()),
        NRPLANAR_FIELD(damping, "N s/m^(p+1)",
                       "Hunt-Crossley damping lambda (lambda / k is the 3 alpha / 2 of Hunt and Crossley)",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(friction, "", "Coulomb friction coefficient mu: the contact slides at |F_t| = mu F_n",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(exponent, "", "exponent p of the penetration (1: linear spring, 1.5: Hertz)",
                       catalog::at_least(1)),
        NRPLANAR_FIELD(tangential_stiffness, "N/m",
                       "stiffness k_t of the friction bristle: it sticks within |z| < mu F_n / k_t of its anchor",
                       catalog::positive()),
        NRPLANAR_FIELD(tangential_damping, "N s/m",
                       "damping c_t of the friction bristle; c_t / k_t is its relaxation time", catalog::positive()),
        NRPLANAR_FIELD(radius, "m",
                       "radius of the ball at the tip, and of the links' capsules (> 0 to press on a wall)",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(links, "", "every link touches as a capsule of this radius (false: the tip ball alone)"));
  }
};

namespace detail {
/// delta^p for delta > 0, p >= 1; exact for p = 1 and 2.
template <typename Scalar>
Scalar contact_power(const Scalar& delta, const Scalar& p) {
  using std::exp;
  using std::log;
  if (value_of(p) == 1) return delta;
  if (value_of(p) == 2) return delta * delta;
  return exp(p * log(delta));
}
}  // namespace detail

/// \brief The Hunt-Crossley normal force F_n = max(0, k delta^p + lambda delta^p deltad) [N] (0 for delta <= 0).
/// \param c the contact; \param delta penetration [m]; \param deltad its rate [m/s] (> 0 pressing in)
/// \note Hunt & Crossley, J. Appl. Mech. 42 (1975) 440-445; continuous at delta = 0 (see the file comment).
template <typename Scalar>
Scalar normal_force(const ContactParams<Scalar>& c, const Scalar& delta, const Scalar& deltad) {
  if (!(value_of(delta) > 0)) return Scalar(0);
  const Scalar g = c.stiffness + c.damping * deltad;
  return value_of(g) > 0 ? Scalar(detail::contact_power(delta, c.exponent) * g) : Scalar(0);
}

/// Elastic energy of the normal spring, V_n = k delta^(p+1) / (p+1) [J] (0 for delta <= 0).
template <typename Scalar>
Scalar normal_potential(const ContactParams<Scalar>& c, const Scalar& delta) {
  if (!(value_of(delta) > 0)) return Scalar(0);
  return c.stiffness * delta * detail::contact_power(delta, c.exponent) / (c.exponent + Scalar(1));
}

/// Power dissipated by the normal damping, D_n = (F_n - k delta^p) deltad >= 0 [W], given F_n = normal_force().
template <typename Scalar>
Scalar normal_dissipation(const ContactParams<Scalar>& c, const Scalar& delta, const Scalar& deltad,
                          const Scalar& Fn) {
  if (!(value_of(delta) > 0)) return Scalar(0);
  return (Fn - c.stiffness * detail::contact_power(delta, c.exponent)) * deltad;
}

/// The state of the tangential law at one instant.
template <typename Scalar>
struct FrictionState {
  Scalar trial = Scalar(0);  ///< f* = k_t z + c_t v_t, the bristle force if the slider held [N]
  Scalar force = Scalar(0);  ///< f, the bristle's force on the environment along the tangent [N]; the arm gets -f
  Scalar zd = Scalar(0);     ///< dz/dt, the rate of the bristle deflection [m/s]
  bool stick = false;        ///< |f*| < mu F_n: the slider holds (false when F_n = 0)
};

/// \brief Coulomb friction through an elastic bristle (see the file comment): f and dz/dt from the deflection z,
/// the slip velocity v_t and the slip bound mu F_n.
/// \param c the contact; \param bound mu F_n >= 0 [N]; \param z bristle deflection [m]; \param vt slip velocity of
///        the arm's contact point along the tangent [m/s]
/// \return f [N], dz/dt [m/s], the trial force and stick (|f*| < bound). In stick dz/dt is v_t itself, exactly.
template <typename Scalar>
FrictionState<Scalar> friction(const ContactParams<Scalar>& c, const Scalar& bound, const Scalar& z,
                               const Scalar& vt) {
  FrictionState<Scalar> s;
  s.trial = c.tangential_stiffness * z + c.tangential_damping * vt;
  const double f = value_of(s.trial), b = value_of(bound);
  s.stick = f < b && f > -b;
  if (s.stick) {
    s.force = s.trial;
    s.zd = vt;
  } else {
    s.force = f >= 0 ? bound : Scalar(-bound);
    s.zd = (s.force - c.tangential_stiffness * z) / c.tangential_damping;
  }
  return s;
}

/// Elastic energy of the bristle, V_t = k_t z^2 / 2 [J].
template <typename Scalar>
Scalar tangential_potential(const ContactParams<Scalar>& c, const Scalar& z) {
  return c.tangential_stiffness * z * z / Scalar(2);
}

/// Power dissipated by the bristle's damping and the slider, D_t = f (v_t - dz/dt) + c_t (dz/dt)^2 >= 0 [W].
template <typename Scalar>
Scalar tangential_dissipation(const ContactParams<Scalar>& c, const FrictionState<Scalar>& s, const Scalar& vt) {
  return s.force * (vt - s.zd) + c.tangential_damping * s.zd * s.zd;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
