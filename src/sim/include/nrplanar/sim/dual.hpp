/// @file sim/dual.hpp
/// The forward-mode AutoDiff scalar of the differentiable simulation and the lifting of catalog parameter structs
/// onto it: a Params<double> becomes a Params<Dual> field by field (catalog::for_each_field), each entry with a
/// derivative vector that is a unit vector for the parameters differentiated by and zero for the rest.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <nrplanar/catalog.hpp>
#include <nrplanar/model.hpp>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// The directions one Dual evaluation carries; more are evaluated in chunks of this size. A fixed size: Eigen's
/// AutoDiff cannot mix the empty derivatives of constants with sized ones inside its expressions (dynamic sizes
/// abort on assertions, or compute garbage without them); 8 keeps the cost of one direction small.
inline constexpr int kMaxDirections = 8;
/// The derivative vector (fixed size, on the stack: no heap allocation).
using Derivatives = Eigen::Matrix<double, kMaxDirections, 1>;
/// A number with its derivatives along up to kMaxDirections directions (Eigen's forward-mode AutoDiff).
using Dual = Eigen::AutoDiffScalar<Derivatives>;
/// A vector of Duals: joint angles, velocities or torques with their derivatives (dim n).
using DualVector = Eigen::Matrix<Dual, Eigen::Dynamic, 1>;
/// An arm on Dual: its parameters carry derivatives where a Seeding seeds them.
using DualModel = Model<Dual>;

/// `rebind_t<C<double, N>, S>` = `C<S, N>` and `rebind_t<T<double>, S>` = `T<S>`: a catalog class on another scalar.
template <typename T, typename S>
struct rebind;
/// A class template on a scalar and a size, `C<Old, N>`, moved to the scalar S.
template <template <typename, int> class C, typename Old, int N, typename S>
struct rebind<C<Old, N>, S> {
  /// `C<S, N>`.
  using type = C<S, N>;
};
/// A class template on a scalar only, `C<Old>`, moved to the scalar S.
template <template <typename> class C, typename Old, typename S>
struct rebind<C<Old>, S> {
  /// `C<S>`.
  using type = C<S>;
};
/// `rebind<T, S>::type`: T moved to the scalar S.
template <typename T, typename S>
using rebind_t = typename rebind<T, S>::type;

/// Which directions the entries of one group of parameters (a controller's, a task's, the arm's) carry: the field
/// `name`'s entry e is parameter start.at(name) + e of the run's flat list; the parameters first .. first + size - 1
/// are this evaluation's directions direction .. direction + size - 1 (direction + size <= kMaxDirections; the
/// directions before are the caller's, e.g. the state's, and those beyond stay zero).
struct Seeding {
  /// The number of parameters seeded in this evaluation, 0..kMaxDirections - direction.
  int size = 0;
  /// The index in the run's flat parameter list of this evaluation's first seeded parameter.
  int first = 0;
  /// The derivative that parameter `first` is seeded along.
  int direction = 0;
  /// For each field's name, the index in the run's flat parameter list of its first entry.
  std::map<std::string, int> start;

  /// The value v of entry e of field `name` as a Dual: a unit derivative if it is one of this evaluation's
  /// directions, zero derivatives otherwise.
  Dual lift(double v, const std::string& name, long e) const {
    Dual out(v, Derivatives::Zero());
    const auto it = start.find(name);
    if (it != start.end()) {
      const long k = it->second + e - first;
      if (k >= 0 && k < size) out.derivatives()(direction + k) = 1.0;
    }
    return out;
  }
};

/// scalar_of<T>::type: the Scalar of an Eigen type T, T itself otherwise.
template <typename T, typename = void>
struct scalar_of {
  /// T itself: not an Eigen type.
  using type = T;
};
/// An Eigen type T (it has a Scalar and RowsAtCompileTime): its Scalar.
template <typename T>
struct scalar_of<T, std::void_t<typename T::Scalar, decltype(T::RowsAtCompileTime)>> {
  /// `T::Scalar`.
  using type = typename T::Scalar;
};

/// True when a member of type T (in a Params<Dual>) is differentiable: a Dual number or an Eigen object of Duals.
template <typename T>
constexpr bool is_dual_field() {
  return std::is_same_v<typename scalar_of<T>::type, Dual>;
}

/// The number of entries of a differentiable member (1 for a number; an Eigen member's size; points: 2 m).
template <typename T>
long field_size(const T& member) {
  if constexpr (std::is_same_v<T, Dual> || std::is_arithmetic_v<T>) {
    return 1;
  } else {
    return static_cast<long>(member.size());
  }
}

/// A differentiable field of a parameter struct: its name, number of entries and typical magnitude (the largest
/// |entry|, 1 when all are zero: its sensitivities' absolute tolerance is the state's over it).
struct FieldSize {
  /// The field's name, as in its field table.
  std::string name;
  /// Its number of entries (1 for a number, the size of an Eigen member).
  long size;
  /// Its typical magnitude: the largest |entry|, 1 when all are zero.
  double scale = 1.0;
};

/// The typical magnitude of a double member: its largest |entry|, 1 when that is zero (or it has no entries).
template <typename T>
double field_scale(const T& member) {
  double m = 0;
  if constexpr (std::is_arithmetic_v<T>) m = std::abs(static_cast<double>(member));
  else if (member.size() > 0) m = member.cwiseAbs().maxCoeff();
  return m > 0 && std::isfinite(m) ? m : 1.0;
}

/// The differentiable fields of `p` (a Params<double>): the members that are numbers or vectors of the Scalar
/// (double settings such as singular_tolerance, integers, choices and criteria are not), with their sizes.
template <typename Pd>
std::vector<FieldSize> differentiable_fields(const Pd& p) {
  using Pa = rebind_t<Pd, Dual>;
  std::vector<FieldSize> out;
  Pa probe;
  catalog::for_each_field(p, [&](const auto& row, const auto& member) {
    using M = std::decay_t<decltype(row.get(probe))>;
    if constexpr (is_dual_field<M>()) out.push_back({row.name, field_size(member), field_scale(member)});
  });
  return out;
}

/// The parameters `p` on Dual: differentiable members lifted entry by entry (Seeding::lift, entries in storage
/// order: points column by column, x then y), every other member copied. A set criterion function (double only)
/// cannot be lifted: ParameterError naming it.
template <typename Pd>
rebind_t<Pd, Dual> lift_params(const Pd& p, const Seeding& s) {
  using Pa = rebind_t<Pd, Dual>;
  Pa out;
  catalog::for_each_field(p, [&](const auto& row, const auto& from) {
    auto& to = row.get(out);
    using From = std::decay_t<decltype(from)>;
    using To = std::decay_t<decltype(to)>;
    if constexpr (is_dual_field<To>()) {
      if constexpr (std::is_same_v<To, Dual>) {
        to = s.lift(static_cast<double>(from), row.name, 0);
      } else {
        to.resize(from.rows(), from.cols());
        for (Eigen::Index k = 0; k < from.size(); ++k) to.data()[k] = s.lift(from.data()[k], row.name, k);
      }
    } else if constexpr (catalog::type_of<From>() == catalog::Type::criterion) {
      if (from)
        throw ParameterError(row.name, std::string(row.name) + ": a criterion of the null-space term is not "
                                           "differentiable yet (it is a double function); leave it out for "
                                           "sensitivities, gradients and the exact Jacobian");
    } else if constexpr (std::is_enum_v<To> && std::is_enum_v<From>) {
      to = static_cast<To>(from);  // the same enum, declared in the double and the Dual parameter struct
    } else if constexpr (std::is_assignable_v<To&, const From&>) {
      to = from;
    } else {  // a task or a world inside the parameters: its double objects have no Dual copy yet
      throw ParameterError(row.name, std::string(row.name) + ": this kind holds a task or obstacles as a "
                                         "parameter, which sensitivities, gradients and the exact Jacobian do not "
                                         "differentiate yet");
    }
  });
  return out;
}

/// The arm's parameters that a run may be differentiated by, with their sizes: L, Lc, m, I (one per link), B (its
/// diagonal, one per joint), m_load and g0.
inline std::vector<FieldSize> model_fields(const Modeld& model) {
  const long n = model.n();
  return {{"L", n, field_scale(model.L())},           {"Lc", n, field_scale(model.Lc())},
          {"m", n, field_scale(model.m())},           {"I", n, field_scale(model.I())},
          {"B", n, field_scale(model.B())},           {"m_load", 1, field_scale(model.m_load())},
          {"g0", 1, field_scale(model.g0())}};
}

/// The arm on Dual, seeded by `s` (field names as model_fields; B by its diagonal, the off-diagonal entries with
/// zero derivatives). A seeded B needs friction in the arm: the structure of B (none, diagonal, full) is fixed at
/// construction from its values, so an arm without friction would drop B's derivative; ParameterError then.
inline DualModel lift_model(const Modeld& model, const Seeding& s) {
  const long n = model.n();
  ArmParams<Dual> p;
  auto vec = [&](const Eigen::VectorXd& v, const char* name) {
    DualVector out(n);
    for (long i = 0; i < n; ++i) out(i) = s.lift(v(i), name, i);
    return out;
  };
  p.L = vec(model.L(), "L");
  p.Lc = vec(model.Lc(), "Lc");
  p.m = vec(model.m(), "m");
  p.I = vec(model.I(), "I");
  if (s.start.count("B") && model.friction() == Friction::none)
    throw ParameterError("B", "B: the arm has no friction (B = 0), and the algorithms skip a B that is zero at "
                              "construction; give the arm a nonzero B to differentiate by it");
  p.B.resize(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      p.B(i, j) = i == j ? s.lift(model.B()(i, j), "B", i) : Dual(model.B()(i, j), Derivatives::Zero());
  p.m_load = s.lift(model.m_load(), "m_load", 0);
  p.g0 = s.lift(model.g0(), "g0", 0);
  return DualModel(p);
}

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
