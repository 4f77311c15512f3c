// The allocation check of the no-malloc tests: include first, before any Eigen header. EIGEN_RUNTIME_NO_MALLOC
// reports through eigen_assert, which NDEBUG silences; a throwing eigen_assert keeps the check alive in optimised
// builds. NoMalloc forbids allocation while it lives.
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x) \
  do {                  \
    if (!(x)) throw std::runtime_error(#x); \
  } while (0)

#include <Eigen/Core>

namespace nomalloc {
struct NoMalloc {
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMalloc(const NoMalloc&) = delete;
  NoMalloc& operator=(const NoMalloc&) = delete;
};
}  // namespace nomalloc
