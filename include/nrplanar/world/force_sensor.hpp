/// @file world/force_sensor.hpp
/// A force sensor at the tip (issue 13, part 3): the contact force seen through a first-order low-pass, read at
/// sample instants with optional Gaussian noise from a seeded, counter-based generator.
///
/// Which filter, and why: the low-pass is a continuous state of the ODE, s' = (F - s) / T (two states, x and y),
/// integrated by CVODE with the arm. It is then exact under CVODE's error control, defined at every time (for a
/// continuous controller and for the output samples alike) and independent of the control period; a discrete
/// filter updated at the ticks would depend on the period and could not serve a continuous controller. The noise
/// is white measurement noise added when a sample is read: noise inside the right-hand side would break CVODE's
/// error control (and its step-size selection). Sample k gets n_k = sigma (xi_1, xi_2), xi ~ N(0, 1) drawn from a
/// hash of (seed, k), so the same sample always reads the same value, however often CVODE re-evaluates and in
/// whatever order samples are read. The chain is a sensor's analog bandwidth (T) followed by noise at the
/// converter; with T = 0 the reading is the true force plus noise.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

#include "../catalog.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of the tip force sensor (a catalog kind: ForceSensor in Python, the [force_sensor] section).
template <typename Scalar>
struct ForceSensorParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "force_sensor", "ForceSensor",
      "The contact force at the tip as a sensor reads it: a first-order low-pass s' = (F - s) / time_constant (a "
      "state of the simulation) and, at each sample, Gaussian noise of standard deviation noise per axis, the same "
      "for the same seed and sample."};
  Scalar time_constant = Scalar(0);  ///< T [s] >= 0; 0: no low-pass
  Scalar noise = Scalar(0);          ///< sigma [N] >= 0 per axis
  long seed = 0;                     ///< >= 0

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(time_constant, "s", "time constant of the low-pass (0: none); cut-off 1 / (2 pi T) Hz",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(noise, "N", "standard deviation of the noise on each axis of a sample (0: none)",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(seed, "", "seed of the noise: the same seed gives the same readings", catalog::at_least(0)));
  }
};

/// \brief The tip force sensor: the filter's state derivative for the simulator and the reading of a sample.
template <typename Scalar>
class ForceSensor {
 public:
  /// Its parameters: the low-pass time constant, the noise and its seed.
  using Params = ForceSensorParams<Scalar>;
  /// A planar force in the base frame [N] (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  /// \throws ParameterError naming the field that fails its catalog check.
  explicit ForceSensor(const Params& params = {}) : p_((catalog::check(params), params)) {}

  /// Number of ODE states: 2 (the filtered x and y force) with a low-pass, 0 without.
  int states() const { return value_of(p_.time_constant) > 0 ? 2 : 0; }

  /// \brief The filter's rate s' = (F - s) / T [N/s]. \param force F, the true force [N]; \param state s [N]
  /// \note Only with states() == 2.
  Vector2 derivative(const Vector2& force, const Vector2& state) const { return (force - state) / p_.time_constant; }

  /// \brief The reading of sample k: the filtered force s (or, without a low-pass, the true force F) plus noise(k).
  /// \param force F [N]; \param state s [N] (ignored without a low-pass); \param sample k >= 0, e.g. the control tick
  Vector2 read(const Vector2& force, const Vector2& state, std::uint64_t sample) const {
    return (states() ? state : force) + noise(sample);
  }

  /// \brief The noise of sample k, sigma (xi_1, xi_2) [N]: Box-Muller on two uniforms from splitmix64 of (seed, k).
  Vector2 noise(std::uint64_t sample) const {
    if (!(value_of(p_.noise) > 0)) return Vector2::Zero();
    const std::uint64_t key = mix(static_cast<std::uint64_t>(p_.seed)) + 2 * sample;  // a stream per seed
    const double u1 = uniform(key), u2 = uniform(key + 1);
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 6.283185307179586476925 * u2;
    return p_.noise * Vector2(Scalar(r * std::cos(a)), Scalar(r * std::sin(a)));
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }

 private:
  /// splitmix64's output for the state x (Steele, Lea & Flood 2014): a bijection of 64-bit words.
  static std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }
  /// A uniform number in (0, 1] from the 53 high bits of mix(x).
  static double uniform(std::uint64_t x) { return (static_cast<double>(mix(x) >> 11) + 1.0) * 0x1.0p-53; }

  Params p_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
