/// @file task/parameter.hpp
/// A task as a parameter of a controller (a secondary task): any callable that writes the reference at a time.
#pragma once

#include <nrplanar/abi.hpp>

#include <functional>

#include "../catalog.hpp"
#include "reference.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief A task given to a controller as one of its parameters (TaskPriorityControl's secondary task): a callable
/// f(t, ref) that fills the reference at time t [s], as every task of task.hpp does; empty for none. In Python and
/// in run files it is a task of the catalog, by kind and parameters (Type::task).
template <typename Scalar>
struct TaskParameter : std::function<void(const Scalar&, TaskReference<Scalar>&)> {
  using std::function<void(const Scalar&, TaskReference<Scalar>&)>::function;
  static constexpr catalog::Type catalog_type = catalog::Type::task;  ///< a catalog field of its own type
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
