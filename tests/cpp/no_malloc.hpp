// Include first in a test that proves calls allocate nothing: EIGEN_RUNTIME_NO_MALLOC reports through eigen_assert,
// which NDEBUG turns off, so eigen_assert throws here instead (both must come before any Eigen include); that also
// turns any out-of-range Eigen index into a failure. NoMalloc forbids Eigen's heap allocation while alive.
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x)                                     \
  do {                                                      \
    if (!(x)) throw std::runtime_error("eigen_assert: " #x); \
  } while (0)

#include <Eigen/Core>

/// Forbids heap allocation by Eigen while alive; re-enables it even when a check throws.
struct NoMalloc {
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMalloc(const NoMalloc&) = delete;
  NoMalloc& operator=(const NoMalloc&) = delete;
};
