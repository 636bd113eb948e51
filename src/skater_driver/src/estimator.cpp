// The controller's state estimate (estimator.h).
#include "skater_driver/estimator.h"

#include "skater_driver/faults.h"

#include <cmath>

namespace skater_driver
{
StateEstimator::StateEstimator(const EstimatorParams& p, const std::array<PotMap, 2>& maps)
  : p_(p), maps_(maps), checks_(p.checks)
{
  for (auto& v : vel_)
    v = VelocityEstimator(p.velocity_cutoff_hz);
  for (auto& v : vel_slow_)
    v = VelocityEstimator(p.slow_cutoff_hz);
  vel_free_ = VelocityEstimator(p.free_velocity_cutoff_hz);
}

void StateEstimator::setMaps(const std::array<PotMap, 2>& maps)
{
  maps_ = maps;
  checks_.reset();
  if (ready_)
    restart();
}

void StateEstimator::restart()
{
  for (int j = 0; j < 2; ++j)
  {
    q_[j] = maps_[j].angle(pot_[j]);
    vel_[j].reset(q_[j]);
    vel_slow_[j].reset(q_[j]);
    qd_[j] = 0.0;
    qd_slow_[j] = 0.0;
    q_lp_[j] = q_[j];
  }
}

uint32_t StateEstimator::update(bool have_sensor, const std::array<uint16_t, 2>& pot, int64_t encoder, double dt,
                                const DriveState& d)
{
  sensor_dt_ += dt;
  if (!have_sensor)
    return 0;
  bool jumped = false;
  if (ready_)
    for (int j = 0; j < 2; ++j)
      if (checks_.jump(j, pot[j], std::abs(maps_[j].gain), sensor_dt_, qd_[j], d.tau_max[j],
                       d.inertia[j] > 0.0 ? d.inertia[j] : 1.0))
        jumped = true;
  if (jumped)
  {
    // the safety checks see the reading (pot range, limits, tracking name what it says), the
    // estimators never do: restarted at it, zero velocity; the fault zeroes the motors now
    pot_ = pot;
    restart();
    checks_.reset();
    sensor_dt_ = 0.0;
    return fault::kSensorJump;
  }
  pot_ = pot;
  enc_count_ = encoder;
  const double psi3 = 2.0 * M_PI * static_cast<double>(enc_count_) / p_.encoder_counts_per_rev;
  for (int j = 0; j < 2; ++j)
    q_[j] = maps_[j].angle(pot_[j]);
  uint32_t causes = 0;
  if (!ready_)
    initialise(psi3);
  else
    causes = advance(psi3, d);
  psi3_ = psi3;
  sensor_dt_ = 0.0;
  return causes;
}

void StateEstimator::initialise(double psi3)
{
  for (int j = 0; j < 2; ++j)
  {
    vel_[j].reset(q_[j]);
    vel_slow_[j].reset(q_[j]);
  }
  q_lp_ = q_;
  vel_free_.reset(psi3);
  ready_ = true;
}

uint32_t StateEstimator::advance(double psi3, const DriveState& d)
{
  // low-pass coefficient for this sample interval (recomputed only when it changes: a missed
  // frame doubles it)
  if (sensor_dt_ != lp_dt_)
  {
    lp_dt_ = sensor_dt_;
    lp_a_ = 1.0 - std::exp(-2.0 * M_PI * p_.slow_cutoff_hz * sensor_dt_);
  }
  const double a = lp_a_;
  for (int j = 0; j < 2; ++j)
  {
    qd_[j] = vel_[j].update(q_[j], sensor_dt_);
    // slow estimate: the filtered differentiator on the low-passed angle (second order: on the
    // raw angle its high-frequency gain would pass the pots' noise at 0.03 rad/s)
    q_lp_[j] += a * (q_[j] - q_lp_[j]);
    qd_slow_[j] = vel_slow_[j].update(q_lp_[j], sensor_dt_);
  }
  psi3_dot_ = vel_free_.update(psi3, sensor_dt_);
  // stuck: the torque applied over this interval would have moved a healthy arm
  uint32_t causes = 0;
  for (int j = 0; j < 2; ++j)
    if (d.driven && checks_.stuck(j, pot_[j], std::abs(maps_[j].gain), sensor_dt_, d.tau_net[j], qd_[j], d.inertia[j]))
      causes |= fault::kSensorStuck;
  if (!d.driven)
    checks_.resetStuck();
  return causes;
}

}  // namespace skater_driver
