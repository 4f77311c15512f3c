/// @file task/target.hpp
/// What a task moves: a point of the arm (the tip, a joint, any point of a link) and, optionally, the orientation
/// of the last link; a field group of every task's parameters.
#pragma once

#include <nrplanar/abi.hpp>

#include <string>
#include <vector>

#include "../catalog.hpp"
#include "reference.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief The point a task moves and its optional orientation part (a field group of the tasks' parameters).
///
/// link = -1 is the tip; link = k (0..n-1) with along = a is the point at distance a from joint k along link k
/// (a = 0: joint k itself, a = L_k: joint k+1; a > L_k lies on the link's line beyond its end, a tool point).
/// phi empty: the task has m = 2 rows (x, y). phi = [phi0] adds the absolute angle of the last link,
/// phi_n = q_1 + ... + q_n, held at phi0; phi = [phi0, phi1] moves it from phi0 to phi1 with quintic timing in
/// phi_T seconds from phi_t0 (m = 3: x, y, phi). phi_n is not wrapped: phi0 = phi_n + 2 pi asks for a full turn.
template <typename Scalar>
struct TaskTarget {
  int link = -1;               ///< -1: the tip
  Scalar along = Scalar(0);    ///< [m]
  std::vector<double> phi;     ///< [rad]: none, [phi0] or [phi0, phi1]
  Scalar phi_T = Scalar(1);    ///< [s]
  Scalar phi_t0 = Scalar(0);   ///< [s]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(link, "", "the link whose point the task moves, 0..n-1 (link k runs from joint k to joint "
                                 "k+1); -1: the tip",
                       catalog::at_least(-1)),
        NRPLANAR_FIELD(along, "m", "distance of that point from joint `link` along the link (0: the joint; unused "
                                   "for the tip)",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(phi, "rad", "orientation of the last link, q_1 + ... + q_n: [] none, [phi0] held, "
                                   "[phi0, phi1] moved from phi0 to phi1 with quintic timing"),
        NRPLANAR_FIELD(phi_T, "s", "duration of the orientation's move from phi0 to phi1", catalog::positive()),
        NRPLANAR_FIELD(phi_t0, "s", "start time of the orientation's move"));
  }

  /// The rule between the fields: phi has at most two entries. \throws ParameterError on "phi".
  void check(long /*n*/) const {
    if (phi.size() > 2)
      detail::fail("phi", "expected [] (no orientation), [phi0] or [phi0, phi1], got " + std::to_string(phi.size()) +
                              " numbers");
  }

  /// Writes the target part of `ref` at time t [s]: link, along, orientation and phi [rad], phid, phidd.
  void target(const Scalar& t, TaskReference<Scalar>& ref) const {
    ref.link = link;
    ref.along = along;
    ref.orientation = !phi.empty();
    if (phi.empty()) return;
    const Scalar phi0(phi[0]);
    if (phi.size() == 1) {
      ref.phi = phi0;
      ref.phid = ref.phidd = Scalar(0);
      return;
    }
    const Scalar dphi = Scalar(phi[1]) - phi0;
    Scalar s, sd, sdd;
    const bool moving = detail::quintic_move(t, phi_t0, phi_T, s, sd, sdd);
    ref.phi = phi0 + s * dphi;
    ref.phid = moving ? Scalar(sd / phi_T * dphi) : Scalar(0);
    ref.phidd = moving ? Scalar(sdd / (phi_T * phi_T) * dphi) : Scalar(0);
  }
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
