/// @file task.hpp
/// All tasks: fixed point, straight line, circle, splined path at constant path velocity, the time-optimal motion
/// along a splined path.
#pragma once

#include <nrplanar/abi.hpp>

#include <tuple>

#include "task/reference.hpp"
#include "task/point.hpp"
#include "task/line.hpp"
#include "task/circle.hpp"
#include "task/spline_path.hpp"
#include "task/time_optimal_path.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The catalog of tasks: built as T(T::Params) (those with `needs_model`: T(model, T::Params, q_start)), called as
/// task(t, ref); `duration()` where the motion ends.
template <typename Scalar>
using Tasks = std::tuple<PointTask<Scalar>, LineTask<Scalar>, CircleTask<Scalar>, SplinePathTask<Scalar>,
                         TimeOptimalPathTask<Scalar>>;

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
