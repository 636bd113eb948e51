// The driver's point-to-point move (the move service, Request::kMove): a minimum-jerk profile
// from where the reference is to a target, and the one check of whether it is feasible, used by
// the node (for a message naming the limit) and by the controller (which decides). ROS-free;
// profile, reference and checkMove() are RT-safe (no allocation); describe() allocates.
//
// Profile (Flash & Hogan 1985): p(t) = p0 + d s(x), x = t / T in [0, 1], d = p1 - p0,
//   s(x) = x^3 (10 - 15 x + 6 x^2),  s'(x) = 30 x^2 (1 - x)^2,  s''(x) = 60 x (1 - 3 x + 2 x^2),
// so the velocity is d s'(x) / T and the acceleration d s''(x) / T^2. Their peaks:
//   max s'  = s'(1/2) = 15/8,  max |s''| = |s''((3 -+ sqrt 3) / 6)| = 10 / sqrt 3.
#pragma once

#include "skater_driver/script.h"
#include "skater_driver/script_validator.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace skater_driver
{
/// The minimum-jerk shape s(x) and its derivatives in x (not in time).
struct MinJerk
{
  static double position(double x)
  {
    return x * x * x * (10 - 15 * x + 6 * x * x);
  }
  static double velocity(double x)
  {
    return 30 * x * x * (1 - x) * (1 - x);
  }
  static double acceleration(double x)
  {
    return 60 * x * (1 - 3 * x + 2 * x * x);
  }
  /// max over [0, 1] of s'(x), at x = 1/2
  static constexpr double kPeakVelocity = 15.0 / 8.0;
  /// max over [0, 1] of |s''(x)|, at x = (3 -+ sqrt 3) / 6
  static double peakAcceleration()
  {
    return 10.0 / std::sqrt(3.0);
  }
};

/// A move of both arms from `from` to `to` in T seconds, started at loop time t0.
class MoveReference
{
public:
  void start(const std::array<double, 2>& from, const std::array<double, 2>& to, double t0, double duration)
  {
    from_ = from;
    to_ = to;
    t0_ = t0;
    T_ = duration;
  }
  /// The reference at loop time t [s]. @return true once the move has ended: r is then the
  /// target at rest.
  bool evaluate(double t, Reference& r) const;
  const std::array<double, 2>& target() const
  {
    return to_;
  }

private:
  std::array<double, 2> from_{ { 0, 0 } }, to_{ { 0, 0 } };
  double t0_ = 0.0, T_ = 1.0;
};

/// The verdict of checkMove(): what is wrong first, for which arm, with the numbers.
struct MoveCheck
{
  enum Code : uint8_t
  {
    kOk,
    kBadDuration,  ///< duration not finite or <= 0
    kOutsideBand,  ///< target outside [lower + position_margin, upper - position_margin]
    kTooFast,      ///< peak velocity or acceleration over the script limits
  };
  Code code = kOk;
  int joint = -1;                                       ///< 0 arm1_joint, 1 arm2_joint (-1: both/none)
  double target = 0.0;                                  ///< [rad]
  double lo = 0.0, hi = 0.0;                            ///< the band [rad]
  double distance = 0.0;                                ///< |target - from| [rad]
  double peak_velocity = 0.0, peak_acceleration = 0.0;  ///< the profile's [rad/s], [rad/s^2]
  bool ok() const
  {
    return code == kOk;
  }
};

/// Is a minimum-jerk move from `from` to `target` in `duration` s within `lim`: the target inside
/// the joint limits minus lim.position_margin (the band a script's every sample must keep; the
/// safety fault's safety/limit_margin lies outside it) and the profile's peak velocity and
/// acceleration (15/8 d/T, 10/sqrt(3) d/T^2) within lim.max_velocity, lim.max_acceleration.
/// Checks arm 1 completely, then arm 2. RT-safe.
MoveCheck checkMove(const ScriptLimits& lim, const std::array<double, 2>& from, const std::array<double, 2>& target,
                    double duration);

/// The verdict in words, naming the joint, the value and the limit ("" for kOk). Allocates.
std::string describe(const MoveCheck& c, const ScriptLimits& lim, double duration);

}  // namespace skater_driver
