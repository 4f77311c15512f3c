/// @file scalar.hpp
/// Scalar-generic helpers: the plain value of any scalar (double, float, AutoDiff, counting scalars),
/// used for validation and error messages only, never inside the arithmetic of an algorithm.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace nrplanar {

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

namespace detail {
/// A number as a short string for messages ("-1", "0.25", "nan").
inline std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Throws std::invalid_argument with "<what>: <message>"; kept out of line of the hot paths.
[[noreturn]] inline void fail(const std::string& what, const std::string& message) {
  throw std::invalid_argument(what + ": " + message);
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

}  // namespace nrplanar
