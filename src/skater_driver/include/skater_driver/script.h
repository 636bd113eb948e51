// A joint script (the memo's scripter.c output: time-stamped arm set-points) and its C2
// interpolation: position, velocity and acceleration of both arms at any time.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace skater_driver
{
/// A script as received (from the planner's message or a file): knot times [s] from the script's
/// start, and for each knot the arm positions [rad], optionally velocities [rad/s] and
/// accelerations [rad/s^2], in the order of `joint_names`.
struct Script
{
  std::vector<std::string> joint_names;
  std::vector<double> times;
  std::vector<std::vector<double>> positions;      ///< [knot][joint]
  std::vector<std::vector<double>> velocities;     ///< empty, or [knot][joint]
  std::vector<std::vector<double>> accelerations;  ///< empty, or [knot][joint]
};

/// Reference of both arms at one time (arm1_joint, arm2_joint).
struct Reference
{
  std::array<double, 2> q{ { 0.0, 0.0 } };    ///< [rad]
  std::array<double, 2> qd{ { 0.0, 0.0 } };   ///< [rad/s]
  std::array<double, 2> qdd{ { 0.0, 0.0 } };  ///< [rad/s^2]
};

/// Piecewise-quintic, C2 interpolation of a script, built once (allocates), evaluated in the
/// real-time loop (no allocation, O(1) for increasing times via a cursor).
///
/// - positions, velocities and accelerations given: quintic Hermite on each segment (C2, passes
///   through every given value);
/// - positions and velocities: quintic Hermite with knot accelerations from central differences
///   of the given velocities (C2);
/// - positions only: cubic spline clamped to zero velocity at both ends (C2).
/// Before the first knot the first position is held, after the last one the last (v = a = 0).
class ScriptInterpolator
{
public:
  ScriptInterpolator() = default;
  /// @param s a script with joints already in the order (arm1_joint, arm2_joint), >= 2 knots,
  ///          strictly increasing finite times (see ScriptValidator). @throw std::invalid_argument
  explicit ScriptInterpolator(const Script& s);

  /// Reference at time t [s] from the script's start.
  Reference evaluate(double t) const;

  double duration() const
  {
    return t_.empty() ? 0.0 : t_.back() - t_.front();
  }
  double startTime() const
  {
    return t_.empty() ? 0.0 : t_.front();
  }
  double endTime() const
  {
    return t_.empty() ? 0.0 : t_.back();
  }
  bool empty() const
  {
    return t_.empty();
  }
  std::size_t knots() const
  {
    return t_.size();
  }
  /// Index of the segment containing t (knot i..i+1), clamped to [0, knots-2].
  std::size_t segmentAt(double t) const;

private:
  std::vector<double> t_;
  // per segment, per joint: 6 polynomial coefficients in (t - t_i)
  std::vector<std::array<std::array<double, 6>, 2>> c_;
  mutable std::size_t cursor_ = 0;
};

/// Quintic Hermite coefficients on [0, h] through (p0, v0, a0) and (p1, v1, a1).
std::array<double, 6> quinticHermite(double p0, double v0, double a0, double p1, double v1, double a1, double h);

}  // namespace skater_driver
