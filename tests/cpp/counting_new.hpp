// Include first, instead of no_malloc.hpp, in a test that must also see allocations outside Eigen (std::vector,
// std::string, lambdas): the global operator new and delete, every plain and nothrow form, replaced by ones that
// count. Replacement functions cannot be inline, so one translation unit per program includes this (each test
// program is one); the sanitizers see malloc paired with free throughout.
#pragma once

#include "no_malloc.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

/// Calls of the global operator new so far.
inline std::atomic<long>& allocations() {
  static std::atomic<long> count{0};
  return count;
}

// GCC 12 sees the inlined pair as new with free and warns.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++allocations();
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++allocations();
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

/// NoMalloc that also counts every operator new while alive.
struct CountingNoMalloc : NoMalloc {
  long before = allocations().load();
  long count() const { return allocations().load() - before; }
};
