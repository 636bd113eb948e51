// Plausibility of the potentiometer readings (doc/driver.md "Trusting the box"): a reading that
// jumps further in one sample than the arm can move is a sensor fault, never motion; a reading
// that does not move while the driver's torque would have moved a healthy arm is a stuck sensor.
// ROS-free, RT-safe (no allocation), one instance per controller, both arms.
//
// Jump: the arm cannot move further between two samples dt apart than its estimated velocity
// carries it, v dt, plus what the largest motor torque adds, tau_max dt^2 / (2 J); on top the
// pots' noise and quantisation (jump_slack counts). |n - n_prev - v dt / c| > that is a jump.
//
// Stuck: once the arm is estimated at rest (|v| <= rest_velocity, the loop's 40 Hz estimate),
// from the sample at which the reading last moved by >= 2 counts (the window start, anchor n0,
// velocity v0), the driver integrates the displacement a healthy arm would have made under the
// torque it applied: D(t) = v0 t + int_0^t int_0^s tau_eff / J. (Windows open only at rest: a
// decelerating arm's velocity estimate lags, and v0 t would then dominate D.) The arm's
// own equation of motion with the body free (J = the reduced inertia of the model) says a
// healthy pot would then read about n0 + D / c. While the reading stays within 1 count of n0,
// |D| > stuck_counts c means the sensor is stuck. tau_eff = sign(tau) max(0, |tau| - floor)
// leaves out torque the arm's own friction absorbs (0 on the simulator, whose arms have none).
// At the largest torque the time to detection is T = sqrt(2 stuck_counts c J / tau_max), and
// the torque-time the arm can receive meanwhile is tau_max T (driver.md states both).
#pragma once

#include <array>
#include <cstdint>

namespace skater_driver
{
struct SensorCheckParams
{
  double jump_slack_counts = 8.0;   ///< noise + quantisation allowance per sample [counts], > 0
  double stuck_counts = 16.0;       ///< predicted motion that a stuck reading may hide [counts], > 2
  double stuck_torque_floor = 0.0;  ///< torque the arm's friction absorbs [N m], >= 0
  double rest_velocity = 0.05;      ///< windows open only below this estimated speed [rad/s], > 0
};

class SensorChecks
{
public:
  explicit SensorChecks(const SensorCheckParams& p = SensorCheckParams()) : p_(p)
  {
  }
  void configure(const SensorCheckParams& p)
  {
    p_ = p;
  }
  const SensorCheckParams& params() const
  {
    return p_;
  }

  /// Forget the last samples and every window (new pot map, after a jump).
  void reset();
  /// Close the stuck windows only (motors not driven).
  void resetStuck()
  {
    w_ = {};
  }

  /// One fresh sample of arm j. counts = the pot reading, rad_per_count = |d angle / d count|
  /// of its map, dt = time since the last fresh sample [s], v = velocity estimate [rad/s],
  /// tau_max = the largest torque the motor can apply [N m], inertia = reduced inertia [kg m^2].
  /// @return true if the step is beyond what the arm can do (a jump).
  bool jump(int j, double counts, double rad_per_count, double dt, double v, double tau_max, double inertia);

  /// Advances the stuck window of arm j by dt with the torque `tau` that acted over it. Call only
  /// while the motor is driven (hold, move, script). v = the loop's velocity estimate.
  /// @return true if the reading is stuck.
  bool stuck(int j, double counts, double rad_per_count, double dt, double tau, double v, double inertia);

  /// Predicted displacement of arm j in its current window [rad] (for records and tests).
  double predicted(int j) const
  {
    return w_[j].d;
  }

private:
  struct Window
  {
    bool open = false;
    double anchor = 0.0;  // counts
    double v0 = 0.0, p = 0.0, d = 0.0;
  };
  SensorCheckParams p_;
  std::array<bool, 2> have_prev_{ { false, false } };
  std::array<double, 2> prev_{ { 0.0, 0.0 } };
  std::array<Window, 2> w_{};
};

}  // namespace skater_driver
