// The limits the script and move checks are tested against (test_move, test_script_validator):
// a fixed, synthetic set, so that the expected bands (0.898, 5.320) and messages can be written
// down; the checks take limits as input and do not read the URDF (the node fills them from it).
#pragma once

#include "skater_driver/script_validator.h"

namespace skater_driver
{
namespace test
{
inline ScriptLimits scriptLimits()
{
  ScriptLimits l;
  for (auto& j : l.joint)
  {
    j.lower = 0.848;
    j.upper = 5.370;
    j.velocity = 8.0;
    j.effort = 0.6;
  }
  l.position_margin = 0.05;  // band [0.898, 5.320]
  l.max_velocity = 6.0;
  l.max_acceleration = 60.0;
  l.start_tolerance = 0.05;
  return l;
}
}  // namespace test
}  // namespace skater_driver
