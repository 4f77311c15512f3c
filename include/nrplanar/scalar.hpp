/// @file scalar.hpp
/// Scalar-generic helpers: the plain value of any scalar (double, float, AutoDiff, counting scalars),
/// used for validation and error messages only, never inside the arithmetic of an algorithm.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
template <typename S, typename = void>
struct has_value_member : std::false_type {};
template <typename S>
struct has_value_member<S, std::void_t<decltype(std::declval<const S&>().value())>> : std::true_type {};
}  // namespace detail

/// The value of a scalar as a double: AutoDiff-like types (anything with `.value()`) are unwrapped
/// recursively, so nested AutoDiff also works; everything else is converted with static_cast.
template <typename S>
double value_of(const S& x) {
  if constexpr (std::is_arithmetic_v<S>) {
    return static_cast<double>(x);
  } else if constexpr (detail::has_value_member<S>::value) {
    return value_of(x.value());
  } else {
    return static_cast<double>(x);
  }
}

/// A parameter that fails its check: std::invalid_argument whose message names the parameter and the entry
/// ("L[2]: must be > 0, got -1"), with the parameter's name and the entry's index kept apart, so that a form or a
/// run file can mark the right field without reading the message.
class ParameterError : public std::invalid_argument {
 public:
  /// \param field the parameter's name, message the whole message, index the entry (-1: the whole parameter)
  ParameterError(std::string field, const std::string& message, long index = -1)
      : std::invalid_argument(message), field_(std::move(field)), index_(index) {}
  const std::string& field() const { return field_; }  ///< the parameter's name, as in the catalog ("L")
  long index() const { return index_; }                ///< the entry (link, point), -1 for the whole parameter

 private:
  std::string field_;
  long index_;
};

namespace detail {
/// A number as a short string for messages ("-1", "0.25", "nan").
inline std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Throws ParameterError with "<what>: <message>"; `what` is a name, or a name and an entry ("L[2]").
[[noreturn]] inline void fail(const std::string& what, const std::string& message) {
  const std::size_t bracket = what.find('[');
  long index = -1;
  if (bracket != std::string::npos && what.find(',', bracket) == std::string::npos)
    index = std::strtol(what.c_str() + bracket + 1, nullptr, 10);
  throw ParameterError(what.substr(0, bracket), what + ": " + message, index);
}

/// Checks a runtime size; the message names the argument, the expected and the actual size.
inline void check_size(const char* what, long actual, long expected) {
  if (actual != expected) {
    std::ostringstream os;
    os << "expected size " << expected << ", got " << actual;
    fail(what, os.str());
  }
}
}  // namespace detail

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
