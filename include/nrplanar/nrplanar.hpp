/// @file nrplanar.hpp
/// Umbrella header: the whole model of an n-R planar arm.
#pragma once

#include "model.hpp"
#include "data.hpp"
#include "kinmodel.hpp"
#include "dynmodel.hpp"
#include "kinematics.hpp"
#include "point_kinematics.hpp"
#include "rnea.hpp"
#include "crba.hpp"
#include "aba.hpp"
#include "forward_dynamics.hpp"
#include "coriolis.hpp"
#include "energy.hpp"
#include "derivatives.hpp"
