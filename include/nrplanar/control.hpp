/// @file control.hpp
/// All controllers: joint PD + gravity, computed torque, the paper's (16) and its variants, closed-loop IK,
/// task-priority control, saturation in the null space, and the force controllers (impedance, hybrid
/// position/force, admittance).
#pragma once

#include <nrplanar/abi.hpp>

#include <tuple>

#include "control/common.hpp"
#include "control/task_space.hpp"
#include "control/null_space.hpp"
#include "control/pd_gravity.hpp"
#include "control/computed_torque.hpp"
#include "control/pseudoinverse.hpp"
#include "control/damped_least_squares.hpp"
#include "control/operational_space.hpp"
#include "control/minimum_torque.hpp"
#include "control/clik.hpp"
#include "control/task_priority.hpp"
#include "control/sns.hpp"
#include "control/impedance.hpp"
#include "control/hybrid_force.hpp"
#include "control/admittance.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The catalog of controllers: the Python module, the run files and the window offer exactly these, in this order.
/// A controller C is built as C(model, C::Params) and computes tau = f(t, q, qd, ref) (or qd = f(t, q, ref) when
/// C::kinematic is true).
template <typename Scalar, int N = Eigen::Dynamic>
using Controllers = std::tuple<PdGravityControl<Scalar, N>, ComputedTorqueControl<Scalar, N>,
                               PseudoinverseControl<Scalar, N>, DampedLeastSquaresControl<Scalar, N>,
                               OperationalSpaceControl<Scalar, N>, MinimumTorqueControl<Scalar, N>,
                               ClikControl<Scalar, N>, TaskPriorityControl<Scalar, N>, SnsControl<Scalar, N>,
                               ImpedanceControl<Scalar, N>, HybridForceControl<Scalar, N>,
                               AdmittanceControl<Scalar, N>>;

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
