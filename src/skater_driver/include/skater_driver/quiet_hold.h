// The quiet hold (doc/control.md §3a): once an arm has held its reference to within quiet_band
// (error of the low-passed angle) at under quiet_velocity for settle_cycles, its sliding-mode
// command is replaced by a soft PD on the low-passed angle and a slow velocity estimate,
//   tau = J (stiffness e_lp - damping v_slow)   (no feed-forward),
// until |e_lp| exceeds wake_band or the mode leaves hold. Without it the law turns the pots'
// noise into torque dither far above the free joint's break-away torque (URDF <dynamics
// friction>): the body creeps while the arms are held (figures: doc/control.md). ROS-free, RT-safe.
#pragma once

#include "skater_driver/script.h"
#include "skater_driver/sliding_mode.h"

#include <array>

namespace skater_driver
{
/// quiet_band = 0: off (the law always acts).
struct HoldParams
{
  double quiet_band = 0.002;     ///< [rad]
  double wake_band = 0.004;      ///< [rad] >= quiet_band
  double quiet_velocity = 0.01;  ///< [rad/s] of the slow estimate
  double stiffness = 25.0;       ///< [1/s^2] (times the joint's inertia -> N m/rad)
  double damping = 10.0;         ///< [1/s] (times the joint's inertia -> N m s/rad)
  double filter_hz = 5.0;        ///< cut-off of the low-passed angle and the slow velocity [Hz]
  int settle_cycles = 250;       ///< cycles inside the band before the law is let go (>= 1)
};

class QuietHold
{
public:
  explicit QuietHold(const HoldParams& p = HoldParams()) : p_(p)
  {
  }

  /// One cycle of both arms. holding: the controller is in mode hold with reference r. q_lp, v_slow:
  /// the low-passed angles and their slow velocity [rad, rad/s]; inertia: the joints' reduced
  /// inertia [kg m^2]; tau_max [N m]. A quiet arm's out is replaced by the PD (tau_eq 0).
  void apply(bool holding, const Reference& r, const std::array<double, 2>& q_lp, const std::array<double, 2>& v_slow,
             const std::array<double, 2>& inertia, const std::array<double, 2>& tau_max,
             std::array<SlidingModeOutput, 2>& out);
  /// Both arms awake (a fault, a new pot map).
  void wake();
  bool quiet(int j) const
  {
    return quiet_[j];
  }
  const std::array<bool, 2>& quiet() const
  {
    return quiet_;
  }

private:
  HoldParams p_;
  std::array<bool, 2> quiet_{ { false, false } };
  std::array<int, 2> count_{ { 0, 0 } };
};

}  // namespace skater_driver
