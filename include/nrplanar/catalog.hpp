/// @file catalog.hpp
/// One declaration per kind: every controller, task, criterion, obstacle and option set is a plain parameter
/// struct with its defaults and a field table (name, unit, meaning, allowed range). The checks, the Python
/// keywords, the run-file schema, the window's fields and the README's table are all derived from that table.
///
/// A kind declares, next to its C++ code:
///
///     template <typename Scalar> struct LineParams {
///       static constexpr catalog::Kind kind{"line", "LineTask", "A straight line from x0 to x1 ..."};
///       Vector2 x0, x1;         // no default: required
///       Scalar T = 1, t0 = 0;
///       static auto fields() {
///         return std::make_tuple(NRPLANAR_FIELD(x0, "m", "start point", catalog::any(), catalog::from_tip),
///                                NRPLANAR_FIELD(x1, "m", "end point"), ...);
///       }
///     };
///
/// and `catalog::check(params, n)` checks every field against its table entry (then `params.check(n)` for the
/// rules between fields, when the struct has one), throwing ParameterError naming the field and the index.
///
/// A member's catalog Type follows from its C++ type (type_of); a class may also declare its own with
/// `static constexpr catalog::Type catalog_type = ...` (World: Type::obstacles; TaskParameter: Type::task).
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "scalar.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace catalog {

/// Kind flags: what a controller needs and gives.
enum KindFlags : unsigned {
  follows_task = 1u << 0,    ///< a controller that tracks the task reference (a task-space controller)
  velocity_level = 1u << 1,  ///< a kinematic controller: its output is qd, the state q alone
};

/// What a kind is: its run-file name, its C++/Python class name, a one-paragraph summary and its KindFlags.
struct Kind {
  const char* name;     ///< run-file name, snake_case ("pseudoinverse")
  const char* title;    ///< class name in C++ and Python ("PseudoinverseControl")
  const char* summary;  ///< what it does, with the equation
  unsigned flags = 0;   ///< KindFlags
};

/// The value type of a field, deduced from the C++ member (see type_of).
enum class Type {
  number,     ///< a real number (the Scalar)
  integer,    ///< a whole number
  flag,       ///< true or false
  choice,     ///< one of `choices` (an enum member, or a string)
  point,      ///< a point or vector of the plane, 2 numbers
  joints,     ///< one number per joint (n)
  points,     ///< a list of points of the plane (m x 2)
  matrix,     ///< an n x n matrix; a number or n numbers stand for a multiple of I or a diagonal
  numbers,    ///< a list of numbers of any length
  criterion,  ///< a performance criterion (by name, or a C++ gradient function)
  obstacles,  ///< a set of obstacles in the plane (a World: circles, segments, convex polygons)
  task,       ///< a task as a parameter (a secondary task of a controller: by kind and parameters, or a function)
};

/// The name of a Type as written in tables and schemas ("number", "joints", ...).
inline const char* type_name(Type t) {
  switch (t) {
    case Type::number: return "number";
    case Type::integer: return "integer";
    case Type::flag: return "flag";
    case Type::choice: return "choice";
    case Type::point: return "point";
    case Type::joints: return "joints";
    case Type::points: return "points";
    case Type::matrix: return "matrix";
    case Type::numbers: return "numbers";
    case Type::criterion: return "criterion";
    case Type::obstacles: return "obstacles";
    case Type::task: return "task";
  }
  return "?";
}

/// The allowed values of a number (or of every entry of a vector): lo <(=) v <(=) hi, always finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();  ///< the lower bound (-inf: none)
  double hi = std::numeric_limits<double>::infinity();   ///< the upper bound (inf: none)
  bool lo_open = false;  ///< v > lo rather than v >= lo
  bool hi_open = false;  ///< v < hi rather than v <= hi

  /// Whether v is finite and within the bounds.
  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "> 0", ">= 0", "in (0, 1]", "" for any finite number.
  std::string text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
      return std::string("in ") + (lo_open ? "(" : "[") + detail::num(lo) + ", " + detail::num(hi) + (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? "> " : ">= ") + detail::num(lo);
    if (has_hi) return std::string(hi_open ? "< " : "<= ") + detail::num(hi);
    return "";
  }
};

constexpr Range any() { return {}; }  ///< any finite number
constexpr Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }  ///< > 0
constexpr Range nonnegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }  ///< >= 0
/// >= lo
constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
/// in [lo, hi], each end open when asked
constexpr Range between(double lo, double hi, bool lo_open = false, bool hi_open = false) {
  return {lo, hi, lo_open, hi_open};
}

/// The value of a vector or matrix member that was not given: empty for a dynamic size, NaN-filled for a fixed
/// one (which cannot be empty), so that catalog::check can tell it from a given value.
template <typename M>
M unset() {
  if constexpr (M::SizeAtCompileTime == Eigen::Dynamic) return M();
  else return M::Constant(typename M::Scalar(std::numeric_limits<double>::quiet_NaN()));
}

/// True for a member left at unset().
template <typename M>
bool is_unset(const M& m) {
  if (m.size() == 0) return true;
  if constexpr (M::SizeAtCompileTime != Eigen::Dynamic) {
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (!std::isnan(value_of(m.data()[i]))) return false;
    return true;
  }
  return false;
}

/// Field flags.
enum Flags : unsigned {
  none = 0,
  required = 1u << 0,  ///< no default: must be given (a dynamic vector left empty is "not given")
  from_tip = 1u << 1,  ///< a point that a run file may leave out: the task's point (the tip unless the task
                       ///< names another, TaskTarget) at the initial configuration
  from_world = 1u << 2,  ///< obstacles that a run file fills with the run's own obstacles ([[obstacle]]) when the
                         ///< section leaves the field out; set in Python, the field is what it is given
};

/// One row of a kind's table. `get` is a generic accessor, `[](auto& p) -> auto& { return p.member; }`, so that a
/// table of shared fields (gains, null-space terms) serves every struct that inherits them.
template <typename Get>
struct Field {
  const char* name;     ///< the member's name, also in run files and Python
  const char* unit;     ///< SI unit, "" when dimensionless
  const char* doc;      ///< meaning, one sentence
  Range range;          ///< for numbers and for every entry of vectors
  unsigned flags;       ///< Flags
  const char* choices;  ///< "adams|bdf" for a choice, in the order of the enum
  Get get;              ///< the accessor: get(params) is the member
};

/// One row of a table (what NRPLANAR_FIELD writes): the arguments in the order of Field's members.
template <typename Get>
constexpr Field<Get> field(const char* name, Get get, const char* unit, const char* doc, Range range = any(),
                           unsigned flags = none, const char* choices = "") {
  return {name, unit, doc, range, flags, choices, get};
}

/// One quantity a controller reports after each compute(), a row of its `signals()` table (what NRPLANAR_SIGNAL
/// writes): a run records it at every output sample (sim::Result::signals, Python Result.signals).
template <typename Get>
struct Signal {
  const char* name;  ///< the accessor's name, also the Result's column name
  const char* unit;  ///< SI unit, "" when dimensionless
  const char* doc;   ///< meaning, one sentence
  Get get;           ///< get(controller) is the value of the last compute(), as a double
};

/// A row of a signals() table, in the order of Signal's members.
template <typename Get>
constexpr Signal<Get> signal_entry(const char* name, Get get, const char* unit, const char* doc) {
  return {name, unit, doc, get};
}

/// has_signals<C>::value: the controller C declares a signals() table.
template <typename C, typename = void>
struct has_signals : std::false_type {};
template <typename C>
struct has_signals<C, std::void_t<decltype(C::signals())>> : std::true_type {};

/// has_states<C>::value: the controller C has internal states (C::states of them, set_states() before each call,
/// state_rates() after it) that a dynamic run integrates with the arm.
template <typename C, typename = void>
struct has_states : std::false_type {};
template <typename C>
struct has_states<C, std::void_t<decltype(C::states)>> : std::true_type {};

}  // namespace catalog
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar

/// A row of a controller's signals() table: the value of its accessor `name()` after each compute(), with its
/// unit and meaning.
#define NRPLANAR_SIGNAL(name, unit, doc)                                                                         \
  ::nrplanar::catalog::signal_entry(                                                                             \
      #name, [](const auto& c) { return ::nrplanar::value_of(c.name()); }, unit, doc)

/// A table row for member `member`: its name in the table is the C++ name, so that a run-file key, a Python
/// keyword and the C++ field can never differ. Arguments after the member: unit, doc[, range[, flags[, choices]]].
#define NRPLANAR_FIELD(member, ...) \
  ::nrplanar::catalog::field(#member, [](auto& p) -> auto& { return p.member; }, __VA_ARGS__)

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace catalog {

namespace detail {
template <typename T, typename = void>
struct is_eigen : std::false_type {};
template <typename T>
struct is_eigen<T, std::void_t<typename T::Scalar, decltype(T::RowsAtCompileTime)>> : std::true_type {};
template <typename T>
struct is_function : std::false_type {};
template <typename R, typename... A>
struct is_function<std::function<R(A...)>> : std::true_type {};
template <typename T, typename = void>
struct has_catalog_type : std::false_type {};
template <typename T>
struct has_catalog_type<T, std::void_t<decltype(T::catalog_type)>> : std::true_type {};
template <typename T, typename = void>
struct has_check : std::false_type {};
template <typename T>
struct has_check<T, std::void_t<decltype(std::declval<const T&>().check(0L))>> : std::true_type {};
}  // namespace detail

/// The catalog type of a C++ member type.
template <typename T>
constexpr Type type_of() {
  if constexpr (detail::has_catalog_type<T>::value) {
    return T::catalog_type;
  } else if constexpr (std::is_same_v<T, bool>) {
    return Type::flag;
  } else if constexpr (std::is_enum_v<T> || std::is_same_v<T, std::string>) {
    return Type::choice;
  } else if constexpr (std::is_integral_v<T>) {
    return Type::integer;
  } else if constexpr (detail::is_function<T>::value) {
    return Type::criterion;
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    return Type::numbers;
  } else if constexpr (detail::is_eigen<T>::value) {
    if constexpr (T::ColsAtCompileTime == 1) {
      return T::RowsAtCompileTime == 2 ? Type::point : Type::joints;
    } else if constexpr (T::RowsAtCompileTime == 2) {
      return Type::points;  // 2 x m: the points are columns
    } else {
      return Type::matrix;
    }
  } else {
    return Type::number;  // any scalar: double, float, AutoDiff, OpCounter
  }
}

/// The member type a field refers to in the parameter struct P.
template <typename P, typename Get>
using member_t = std::decay_t<decltype(std::declval<Get>()(std::declval<P&>()))>;

/// Calls f(field, member) for every row of P's table, in table order, with the member of `p`.
template <typename P, typename F>
void for_each_field(P& p, F&& f) {
  std::apply([&](const auto&... row) { (f(row, row.get(p)), ...); }, P::fields());
}

/// Calls f(field, type) for every row of P's table without an instance (for tables and docs).
template <typename P, typename F>
void for_each_row(F&& f) {
  std::apply([&](const auto&... row) { (f(row, type_of<member_t<P, std::decay_t<decltype(row.get)>>>()), ...); },
             P::fields());
}

namespace detail {
inline std::string choice_name(const char* choices, long index) {
  std::string all = choices;
  long k = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= all.size(); ++i)
    if (i == all.size() || all[i] == '|') {
      if (k++ == index) return all.substr(start, i - start);
      start = i + 1;
    }
  return "?";
}

inline bool has_choice(const char* choices, const std::string& v) {
  std::string all = std::string("|") + choices + "|";
  return all.find("|" + v + "|") != std::string::npos;
}

template <typename Row, typename M>
void check_entries(const Row& row, const M& m, bool is_matrix) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      const double v = value_of(m(i, j));
      if (!row.range.contains(v)) {
        // a point list (2 x m) is named by point then coordinate, as the user writes it
        const long a = m.rows() == 2 && m.cols() != 1 ? j : i, b = m.rows() == 2 && m.cols() != 1 ? i : j;
        const bool two = is_matrix || (m.rows() == 2 && m.cols() != 1);
        const std::string where = two ? std::to_string(a) + "," + std::to_string(b) : std::to_string(a);
        const std::string rule = row.range.text();
        throw ParameterError(row.name, std::string(row.name) + "[" + where + "]: must be " +
                                           (std::isfinite(v) && !rule.empty() ? rule : "finite") + ", got " +
                                           ::nrplanar::detail::num(v),
                             two ? -1 : a);
      }
    }
}
}  // namespace detail

/// Checks one field's value against its row: finite, in range, n entries for joint vectors and n x n for
/// matrices, present when required. Throws ParameterError naming the field (and the entry).
template <typename Row, typename T>
void check_field(const Row& row, const T& v, long n) {
  constexpr Type type = type_of<T>();
  const std::string name = row.name;
  if constexpr (type == Type::number) {
    const double x = value_of(v);
    if ((row.flags & required) && std::isnan(x)) throw ParameterError(name, name + ": needed, got nan");
    if (!row.range.contains(x)) {
      const std::string rule = row.range.text();
      throw ParameterError(name, name + ": must be " + (std::isfinite(x) && !rule.empty() ? rule : "finite") +
                                     ", got " + ::nrplanar::detail::num(x));
    }
  } else if constexpr (type == Type::integer) {
    if (!row.range.contains(static_cast<double>(v)))
      throw ParameterError(name, name + ": must be " + row.range.text() + ", got " + std::to_string(v));
  } else if constexpr (type == Type::choice) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (!detail::has_choice(row.choices, v))
        throw ParameterError(name, name + ": got '" + v + "'; allowed values: " + row.choices);
    }
  } else if constexpr (type == Type::numbers) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!row.range.contains(v[i]))
        throw ParameterError(name, name + "[" + std::to_string(i) + "]: must be " +
                                       (std::isfinite(v[i]) && !row.range.text().empty() ? row.range.text() : "finite") +
                                       ", got " + ::nrplanar::detail::num(v[i]),
                             static_cast<long>(i));
  } else if constexpr (type == Type::point || type == Type::joints || type == Type::points || type == Type::matrix) {
    if (is_unset(v)) {
      if (row.flags & required) throw ParameterError(name, name + (v.size() ? ": needed, got nan" : ": needed"));
      return;  // an optional vector not given
    }
    if constexpr (type == Type::joints) {
      if (n >= 0 && v.size() != n)
        throw ParameterError(name, name + ": expected " + std::to_string(n) + " entries (one per joint), got " +
                                       std::to_string(v.size()));
    } else if constexpr (type == Type::matrix) {
      if (n >= 0 && (v.rows() != n || v.cols() != n))
        throw ParameterError(name, name + ": expected shape (" + std::to_string(n) + ", " + std::to_string(n) +
                                       "), got (" + std::to_string(v.rows()) + ", " + std::to_string(v.cols()) + ")");
    }
    detail::check_entries(row, v, type == Type::matrix);
  } else if constexpr (type == Type::criterion || type == Type::obstacles || type == Type::task) {
    (void)v;  // each obstacle is checked as it joins the World, a task when it is built
  }
}

/// Checks every field of `p` (n: the number of joints, or -1 when the kind has no joint vectors), then the
/// struct's own rules between fields (`p.check(n)`, if it has one).
template <typename P>
void check(const P& p, long n = -1) {
  std::apply([&](const auto&... row) { (check_field(row, row.get(p), n), ...); }, P::fields());
  if constexpr (detail::has_check<P>::value) p.check(n);
}

/// The value of a choice member as its name.
template <typename Row, typename T>
std::string choice_text(const Row& row, const T& v) {
  if constexpr (std::is_enum_v<T>) return detail::choice_name(row.choices, static_cast<long>(v));
  else return v;
}

/// Sets a choice member from its name; ParameterError listing the allowed names otherwise.
template <typename Row, typename T>
void set_choice(const Row& row, T& member, const std::string& name) {
  if (!detail::has_choice(row.choices, name))
    throw ParameterError(row.name, std::string(row.name) + ": got '" + name + "'; allowed values: " + row.choices);
  if constexpr (std::is_enum_v<T>) {
    for (long k = 0;; ++k)
      if (detail::choice_name(row.choices, k) == name) {
        member = static_cast<T>(k);
        return;
      }
  } else {
    member = name;
  }
}

/// A row as plain data, for tables, docs and other languages.
struct FieldInfo {
  std::string name;     ///< as Field::name
  std::string unit;     ///< as Field::unit
  std::string doc;      ///< as Field::doc
  std::string choices;  ///< as Field::choices
  Type type;            ///< deduced from the member's C++ type
  Range range;          ///< as Field::range
  unsigned flags;       ///< as Field::flags
  bool has_default;  ///< false: required (an optional vector's default is "not given", an empty vector)
};

/// The rows of P's table as plain data.
template <typename P>
std::vector<FieldInfo> describe() {
  std::vector<FieldInfo> out;
  std::apply(
      [&](const auto&... row) {
        auto one = [&](const auto& r) {
          using T = member_t<P, std::decay_t<decltype(r.get)>>;
          constexpr Type type = type_of<T>();
          out.push_back({r.name, r.unit, r.doc, r.choices, type, r.range, r.flags, !(r.flags & required)});
        };
        (one(row), ...);
      },
      P::fields());
  return out;
}

}  // namespace catalog
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
