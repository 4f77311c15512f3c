/// @file nrplanar.hpp
/// Umbrella header: the whole model of an n-R planar arm.
#pragma once

#include "model.hpp"
#include "data.hpp"
#include "kinmodel.hpp"
#include "dynmodel.hpp"
