/// @file criteria.hpp
/// Performance criteria for redundancy resolution, each with its analytic gradient: manipulability, condition
/// number, dynamic manipulability, distance from the joint limits, clearance from the obstacles.
#pragma once

#include <nrplanar/abi.hpp>

#include <tuple>
#include <utility>

#include "criteria/condition_number.hpp"
#include "criteria/dynamic_manipulability.hpp"
#include "criteria/joint_limit_distance.hpp"
#include "criteria/manipulability.hpp"
#include "criteria/obstacle_clearance.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The catalog of criteria: built as C(model, C::Params); value(q) and gradient(q, grad).
template <typename Scalar, int N = Eigen::Dynamic>
using Criteria = std::tuple<Manipulability<Scalar, N>, ConditionNumber<Scalar, N>, DynamicManipulability<Scalar, N>,
                            JointLimitDistance<Scalar, N>, ObstacleClearance<Scalar, N>>;

/// The gradient of a criterion as the `criterion` of a NullSpace term; the criterion (with its workspace) is copied in.
template <typename Criterion>
auto gradient_of(Criterion criterion) {
  return [c = std::move(criterion)](const typename Criterion::Vector& q, typename Criterion::Vector& grad) mutable {
    c.gradient(q, grad);
  };
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
