/// @file control.hpp
/// All controllers: joint PD + gravity, computed torque, the paper's (16) and its variants, closed-loop IK.
#pragma once

#include "control/common.hpp"
#include "control/null_space.hpp"
#include "control/pd_gravity.hpp"
#include "control/computed_torque.hpp"
#include "control/pseudoinverse.hpp"
#include "control/damped_least_squares.hpp"
#include "control/operational_space.hpp"
#include "control/minimum_torque.hpp"
#include "control/clik.hpp"
