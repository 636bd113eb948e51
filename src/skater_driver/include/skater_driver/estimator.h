// The controller's estimate of the arms and the body from the box's sensor signals: pot counts
// -> arm angles on the current maps, the link's continuous encoder count -> psi3, the filtered
// differentiator velocities (doc/control.md §5: 40 Hz for the law, 30 Hz for psi3; the quiet
// hold's low-passed angle and its slow velocity, §3a), and the pot plausibility checks
// (doc/driver.md "Trusting the box"): a jump never reaches the estimates (they restart at the
// reading, at rest), a stuck pot is a fault. ROS-free, RT-safe: update() never allocates.
#pragma once

#include "skater_driver/calibration.h"
#include "skater_driver/sensor_checks.h"
#include "skater_driver/velocity_estimator.h"

#include <array>
#include <cstdint>

namespace skater_driver
{
struct EstimatorParams
{
  double velocity_cutoff_hz = 40.0;       ///< arms [Hz]
  double free_velocity_cutoff_hz = 30.0;  ///< the free joint psi3 [Hz]
  double slow_cutoff_hz = 5.0;            ///< the quiet hold's low-pass and slow velocity [Hz]
  int encoder_counts_per_rev = 2000;
  SensorCheckParams checks;
};

/// What the pot checks need from the rest of the controller (its previous cycle).
struct DriveState
{
  bool driven = false;  ///< the motors were driven (hold, move, script; no fault latched)
  /// torque applied beyond what would have kept arm j still [N m] (the stuck check)
  std::array<double, 2> tau_net{ { 0, 0 } };
  std::array<double, 2> tau_max{ { 0, 0 } };  ///< the largest torque the motors can apply [N m]
  std::array<double, 2> inertia{ { 0, 0 } };  ///< the joints' reduced inertia [kg m^2] (0: not known yet)
};

class StateEstimator
{
public:
  StateEstimator(const EstimatorParams& p, const std::array<PotMap, 2>& maps);

  /// New pot maps: the checks forget their samples; once ready(), the estimates restart at rest
  /// at the last reading on the new maps.
  void setMaps(const std::array<PotMap, 2>& maps);
  /// Restart the estimates at rest at the last reading (also done after a jump).
  void restart();

  /// One cycle, dt [s] after the previous one. With a fresh sensor frame (pot counts, the link's
  /// re-homed encoder count) the estimates advance; without one they hold and the interval adds
  /// up to the next sample. The first frame initialises them (ready() from then on).
  /// @return the fault:: bits the pot checks found (kSensorJump, kSensorStuck), 0 if none.
  uint32_t update(bool have_sensor, const std::array<uint16_t, 2>& pot, int64_t encoder, double dt,
                  const DriveState& d);

  bool ready() const
  {
    return ready_;
  }
  const std::array<PotMap, 2>& maps() const
  {
    return maps_;
  }
  const std::array<double, 2>& q() const
  {
    return q_;
  }  ///< [rad]
  const std::array<double, 2>& qd() const
  {
    return qd_;
  }  ///< [rad/s]
  const std::array<double, 2>& qLp() const
  {
    return q_lp_;
  }  ///< low-passed angles [rad]
  const std::array<double, 2>& qdSlow() const
  {
    return qd_slow_;
  }  ///< [rad/s]
  double psi3() const
  {
    return psi3_;
  }
  double psi3Dot() const
  {
    return psi3_dot_;
  }
  const std::array<uint16_t, 2>& pot() const
  {
    return pot_;
  }
  int64_t encoder() const
  {
    return enc_count_;
  }

private:
  /// The first sample: everything starts there at rest.
  void initialise(double psi3);
  /// A plausible sample after the first, sensor_dt_ after the previous.
  uint32_t advance(double psi3, const DriveState& d);

  EstimatorParams p_;
  std::array<PotMap, 2> maps_;
  SensorChecks checks_;
  std::array<VelocityEstimator, 2> vel_;
  std::array<VelocityEstimator, 2> vel_slow_;
  VelocityEstimator vel_free_;
  bool ready_ = false;
  double sensor_dt_ = 0.0;  ///< time since the last fresh sample [s]
  std::array<uint16_t, 2> pot_{ { 0, 0 } };
  int64_t enc_count_ = 0;
  std::array<double, 2> q_{ { 0, 0 } }, qd_{ { 0, 0 } };
  std::array<double, 2> q_lp_{ { 0, 0 } };
  double lp_dt_ = -1.0, lp_a_ = 0.0;  ///< the low-pass's interval and coefficient
  std::array<double, 2> qd_slow_{ { 0, 0 } };
  double psi3_ = 0.0, psi3_dot_ = 0.0;
};

}  // namespace skater_driver
