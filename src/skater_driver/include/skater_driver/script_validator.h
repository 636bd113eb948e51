// Validates a whole script before anything moves (issue #6 "load script"): joint names, finite
// values, strictly increasing times, every interpolated sample inside the limits with margin,
// velocity and acceleration limits, a start matching the current position. The error names the
// sample and the limit.
#pragma once

#include <skater_can/protocol.h>
#include <skater_description/planar_model.h>
#include "skater_driver/script.h"

#include <array>
#include <string>

namespace skater_driver
{
/// What a script must satisfy.
struct ScriptLimits
{
  std::array<skater_description::JointLimits, 2> joint;  ///< URDF limits of arm1_joint, arm2_joint
  double position_margin = 0.05;                         ///< [rad] kept from each limit
  double max_velocity = 6.0;                             ///< [rad/s] (also capped by the URDF velocity)
  double max_acceleration = 100.0;                       ///< [rad/s^2]
  double start_tolerance = 0.05;                         ///< [rad] |script(0) - current| allowed
  double sample_period = skater_can::kCommandPeriod;     ///< [s] interpolated samples checked at this spacing
  double max_duration = 600.0;                           ///< [s]
};

struct ValidationResult
{
  bool ok = false;
  std::string error;           ///< first violation, naming the sample/knot and the limit
  std::size_t violations = 0;  ///< number of violating samples (first reported)
  Script normalized;           ///< on success: joints reordered to (arm1_joint, arm2_joint)
};

/// Check everything; never throws. `current` are the arms' measured positions [rad].
ValidationResult validateScript(const Script& s, const ScriptLimits& lim, const std::array<double, 2>& current);

}  // namespace skater_driver
