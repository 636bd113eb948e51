// config/rig_physics.yaml in C++: its values and ranges (the generated rig_physics_table.h) and
// the one check of a value against its range, for skater_sim's options and MotorParams.
#pragma once

#include "skater_description/rig_physics_table.h"

#include <cmath>
#include <string>

namespace skater_description
{
namespace rig_physics
{
/// Checks `v` against the range of `key` (and a further lower bound `lower`, for a range with
/// at_least). @param shown the key as messages name it ("" = key).
/// @throw std::invalid_argument "parameter '<shown>' = v is out of range; allowed [lo, hi] unit".
void check(const char* key, double v, const std::string& shown = "", double lower = -HUGE_VAL);
}  // namespace rig_physics
}  // namespace skater_description
