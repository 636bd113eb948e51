// Sliding-mode joint controller with a boundary layer, model-based equivalent control and a small
// proportional-error ("a bit of PE") term, saturated to the amplifier's range (doc/control.md).
// ROS-free; used once per 400 us cycle by the real-time loop.
#pragma once

#include <cmath>

namespace skater_driver
{
/// Saturation: sat(x) = x for |x| <= 1, sign(x) otherwise. Odd: sat(-x) = -sat(x). NaN -> 0.
inline double sat(double x)
{
  if (x > 1.0)
    return 1.0;
  if (x < -1.0)
    return -1.0;
  if (!(x == x))
    return 0.0;
  return x;
}

/// Gains of one joint's sliding-mode loop (doc/control.md, "tuning").
struct SlidingModeGains
{
  double lambda = 20.0;    ///< sliding-surface slope lambda [1/s]: s = de + lambda e
  double phi = 4.0;        ///< boundary-layer thickness Phi [rad/s]
  double k_switch = 40.0;  ///< switching gain K as an acceleration [rad/s^2] (times inertia -> N m)
  double k_pe = 200.0;     ///< proportional-error gain [1/s^2] (times inertia -> N m/rad)
  double tau_max = 0.6;    ///< amplifier/actuator saturation [N m]

  /// Empty string if valid, else a message naming the field, its value and the allowed range.
  const char* check() const;
};

/// The terms of one joint's law, kept for the controller-state topic and the data log.
struct SlidingModeOutput
{
  double e = 0.0;       ///< position error q_d - q [rad]
  double e_dot = 0.0;   ///< velocity error qd_d - qd [rad/s]
  double s = 0.0;       ///< sliding variable s = e_dot + lambda e [rad/s]
  double tau_eq = 0.0;  ///< equivalent control / feed-forward [N m]
  double tau_fb = 0.0;  ///< switching (boundary layer) + proportional-error feedback [N m]
  double tau = 0.0;     ///< total command after saturation [N m]
  bool saturated = false;
};

/// One joint's sliding-mode law.
///
///   e = q_d - q,  e_dot = qd_d - qd,  s = e_dot + lambda e
///   tau = sat_tau( tau_eq + J (K sat(s / Phi) + k_pe e) )
///
/// tau_eq is the model's torque for the reference acceleration qdd_r = qdd_d + lambda e_dot
/// (computed jointly for both arms by RigDynamics and passed in); J is the joint's effective
/// inertia [kg m^2] that turns the acceleration-unit gains into torques.
/// Inside the boundary layer (|s| < Phi) the feedback is linear, J (K/Phi) s + J k_pe e; outside
/// it is J K sign(s) + J k_pe e.
/// @return all terms; tau is finite and |tau| <= tau_max for any input (NaN input -> tau = 0).
SlidingModeOutput slidingModeLaw(const SlidingModeGains& g, double q_d, double qd_d, double q, double qd, double tau_eq,
                                 double inertia);

}  // namespace skater_driver
