// The model part of the sliding-mode law (doc/control.md §2): the rig's equivalent control for
// both arms together, tau_eq = [M_red(q) qdd_r + h(q, qd)] with qdd_r = qdd_d + lambda (qd_d - qd),
// the joints' reduced (locked-momentum) inertia that scales the law's gains, and the torque each
// arm needs to stay still while the other follows its reference (the stuck check counts only the
// torque beyond it). From skater_description::RigDynamics (the URDF). ROS-free, RT-safe.
#pragma once

#include "skater_driver/script.h"
#include "skater_driver/sliding_mode.h"

#include <skater_description/rig_dynamics.h>

#include <array>

namespace skater_driver
{
struct FeedForward
{
  std::array<double, 2> tau_eq{ { 0, 0 } };     ///< [N m]
  std::array<double, 2> inertia{ { 0, 0 } };    ///< reduced inertia M_red,jj [kg m^2]
  std::array<double, 2> still_tau{ { 0, 0 } };  ///< what keeps arm j still [N m]
};

/// At the estimate (q, qd of the arms; psi3_dot of the body; q = (psi3, psi1, psi2) inside
/// RigDynamics) for the reference r. psi3 itself does not enter (the k_ij depend on the shape).
FeedForward rigFeedForward(const skater_description::RigDynamics& dyn, const std::array<SlidingModeGains, 2>& gains,
                           const Reference& r, const std::array<double, 2>& q, const std::array<double, 2>& qd,
                           double psi3, double psi3_dot);

}  // namespace skater_driver
