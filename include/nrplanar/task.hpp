/// @file task.hpp
/// All tasks: fixed point, straight line, circle, splined path at constant path velocity.
#pragma once

#include "task/reference.hpp"
#include "task/point.hpp"
#include "task/line.hpp"
#include "task/circle.hpp"
#include "task/spline_path.hpp"
