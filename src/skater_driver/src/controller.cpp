// The monitor's per-cycle pipeline (controller.h).
#include "skater_driver/controller.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace skater_driver
{
const char* modeName(Mode m)
{
  switch (m)
  {
    case Mode::kIdle: return "idle";
    case Mode::kHold: return "hold";
    case Mode::kMove: return "move";
    case Mode::kScript: return "script";
    case Mode::kCalibrate: return "calibrate";
  }
  return "?";
}

namespace
{
/// The safety thresholds with the URDF's joint limits (their one home).
SafetyConfig withLimits(SafetyConfig s, const RigDynamics& dyn)
{
  for (int j = 0; j < 2; ++j)
  {
    s.lower[j] = dyn.limit(j).lower;
    s.upper[j] = dyn.limit(j).upper;
  }
  return s;
}
}  // namespace

Controller::Controller(const skater_description::Rig& rig, const ControllerParams& p, const PotCalibration& cal)
  : dyn_(rig, skater_description::InertiaMode::kPinned, p.motor.rotor_inertia), p_(p),
    safety_(withLimits(p.safety, dyn_)), maps_(cal.arm), calibrated_(cal.fitted)
  , checks_(p.sensor_checks)
{
  for (auto& v : vel_) v = VelocityEstimator(p.velocity_cutoff_hz);
  for (auto& v : vel_slow_) v = VelocityEstimator(p.hold.filter_hz);
  vel_free_ = VelocityEstimator(p.free_velocity_cutoff_hz);
  applyMaps(cal.arm);
  clear_fault_left_ = p.clear_fault_cycles;
}

void Controller::applyMaps(const std::array<PotMap, 2>& maps)
{
  maps_ = maps;
  SafetyConfig c = safety_.config();
  for (int j = 0; j < 2; ++j)
  {
    const double a = maps_[j].counts(dyn_.limit(j).lower - p_.pot_range_slack);
    const double b = maps_[j].counts(dyn_.limit(j).upper + p_.pot_range_slack);
    c.pot_counts[j] = { { std::max(0.5, std::min(a, b)), std::min(double(skater_can::kAdcMax) - 0.5, std::max(a, b)) } };
  }
  safety_.configure(c);
  checks_.reset();
  if (have_state_)
  {
    restartEstimators();
    for (int j = 0; j < 2; ++j)
    {
      quiet_[j] = false;  // settle again on the new map
      quiet_count_[j] = 0;
    }
  }
}

void Controller::restartEstimators()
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

void Controller::retireScript()
{
  if (!script_) return;
  Event re;
  re.type = Event::kRetired;
  re.script = script_;
  pushEvent(re);
  script_ = nullptr;
}

void Controller::pushEvent(const Event& e)
{
  const std::size_t n = (ev_head_ + 1) % ev_.size();
  if (n == ev_tail_) return;  // full: the loop drains every cycle, cannot happen in practice
  ev_[ev_head_] = e;
  ev_head_ = n;
}

bool Controller::popEvent(Event& e)
{
  if (ev_tail_ == ev_head_) return false;
  e = ev_[ev_tail_];
  ev_tail_ = (ev_tail_ + 1) % ev_.size();
  return true;
}

void Controller::allowFrom(const std::array<double, 2>& q)
{
  allow_lo_ = q;
  allow_hi_ = q;
}

void Controller::enterHold()
{
  const bool tracking = mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript;
  if (!tracking) allowFrom(q_);
  hold_ = tracking ? last_ref_.q : q_;
  mode_ = Mode::kHold;
}

int16_t Controller::torqueToDac(double tau, double w) const
{
  const MotorParams& m = p_.motor;
  double v = m.resistance * tau / m.torque_constant + m.back_emf * w;
  if (!std::isfinite(v)) return 0;
  v = std::max(-m.supply_voltage, std::min(m.supply_voltage, v));
  const double counts = std::round(v / (m.amp_gain * skater_can::kDacVoltsPerCount));
  return static_cast<int16_t>(std::max<double>(skater_can::kSetpointMin, std::min<double>(skater_can::kSetpointMax, counts)));
}

void Controller::handle(const Request& r)
{
  Event ev;
  ev.id = r.id;
  ev.type = Event::kAccepted;
  auto reject = [&](Event::Code c) {
    ev.type = Event::kRejected;
    ev.code = c;
    ev.faults = safety_.latched();
  };
  const bool faulted = safety_.latched() != 0;
  switch (r.type)
  {
    case Request::kNone: return;
    case Request::kEstop:
      estop_request_ = true;  // latched (motors zeroed) in this cycle's step()
      break;
    case Request::kReset:
      if (!faulted)
      {
        clear_fault_left_ = p_.clear_fault_cycles;  // also clear anything latched in the box
        break;
      }
      reset_pending_ = true;
      reset_id_ = r.id;
      clear_fault_left_ = p_.clear_fault_cycles;
      return;  // answered by step() once the latch clears or the attempt times out
    case Request::kDisable:
      retireScript();
      mode_ = Mode::kIdle;
      break;
    case Request::kHold:
      if (faulted) reject(Event::kFaultLatched);
      else if (mode_ == Mode::kCalibrate) reject(Event::kBusy);
      else if (mode_ == Mode::kScript) reject(Event::kScriptRunning);
      else enterHold();
      break;
    case Request::kAbort:
      retireScript();
      if (mode_ == Mode::kCalibrate)
      {
        hold_ = q_;
        allowFrom(q_);
        mode_ = Mode::kHold;
      }
      else if (mode_ != Mode::kIdle)
      {
        enterHold();
      }
      break;
    case Request::kMove:
    {
      if (faulted) { reject(Event::kFaultLatched); break; }
      if (mode_ == Mode::kCalibrate) { reject(Event::kBusy); break; }
      if (mode_ == Mode::kScript) { reject(Event::kScriptRunning); break; }
      if (!have_state_) { reject(Event::kNotCalibrated); break; }
      bool ok = r.duration > 0.0 && std::isfinite(r.duration);
      for (int j = 0; j < 2; ++j)
        ok = ok && r.target[j] >= dyn_.limit(j).lower + p_.safety.limit_margin &&
             r.target[j] <= dyn_.limit(j).upper - p_.safety.limit_margin;
      if (!ok) { reject(Event::kBadTarget); break; }
      retireScript();
      const bool tracking = mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript;
      move_from_ = tracking ? last_ref_.q : q_;
      if (!tracking) allowFrom(q_);
      move_to_ = r.target;
      move_t0_ = last_ref_time_;
      move_T_ = r.duration;
      mode_ = Mode::kMove;
      break;
    }
    case Request::kRunScript:
    {
      bool ok = r.script != nullptr && !faulted && mode_ != Mode::kCalibrate && mode_ != Mode::kScript && have_state_;
      if (ok)
      {
        const Reference s0 = r.script->evaluate(r.script->startTime());
        const bool tracking = mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript;
        for (int j = 0; j < 2; ++j)
          if (!(std::abs(s0.q[j] - (tracking ? last_ref_.q[j] : q_[j])) <= p_.script_start_tolerance)) ok = false;
        if (!ok) reject(Event::kStartMismatch);
      }
      else
      {
        reject(faulted ? Event::kFaultLatched : mode_ == Mode::kScript ? Event::kScriptRunning : Event::kBusy);
      }
      if (!ok)
      {
        Event re;  // never used: hand it straight back
        re.type = Event::kRetired;
        re.script = r.script;
        pushEvent(ev);
        if (r.script) pushEvent(re);
        return;
      }
      retireScript();
      enterHold();  // wait for the start time holding the current reference
      script_ = r.script;
      script_id_ = r.id;
      script_t0_ = r.start_time;
      script_started_ = false;
      mode_ = Mode::kScript;
      break;
    }
    case Request::kCalibrate:
      if (faulted) { reject(Event::kFaultLatched); break; }
      if (mode_ == Mode::kScript) { reject(Event::kScriptRunning); break; }
      if (!have_state_) { reject(Event::kNotCalibrated); break; }
      retireScript();
      hold_ = q_;
      cal_arm_ = 0;
      cal_stop_ = 0;
      cal_ref_ = q_[0];
      cal_t0_ = last_ref_time_;
      cal_rest_ = 0;
      cal_id_ = r.id;
      for (auto& a : cal_data_.n) a = { { 0, 0 } };
      mode_ = Mode::kCalibrate;
      break;
    case Request::kApplyCalibration:
      applyMaps(r.maps);
      calibrated_ = true;
      if (mode_ != Mode::kIdle)
      {
        retireScript();  // a running script is stopped and handed back (as by an abort)
        hold_ = q_;
        allowFrom(q_);
        last_ref_ = Reference();
        last_ref_.q = q_;
        mode_ = Mode::kHold;
      }
      break;
  }
  pushEvent(ev);
}

void Controller::calibrationStep(double t, Reference& r, std::array<double, 2>& tau_max)
{
  const CalibrationParams& c = p_.calibration;
  const int a = cal_arm_;
  r.q = hold_;
  r.qd = { { 0, 0 } };
  r.qdd = { { 0, 0 } };
  if (t - cal_t0_ > c.timeout)
  {
    Event ev;
    ev.type = Event::kRejected;
    ev.code = Event::kCalibrationFailed;
    ev.id = cal_id_;
    pushEvent(ev);
    hold_ = q_;
    allowFrom(q_);
    mode_ = Mode::kHold;
    return;
  }
  if (cal_stop_ < 2)
  {
    const double dir = cal_stop_ == 0 ? -1.0 : 1.0;
    // reference runs toward the stop at `speed`, never more than 1.5 stall_error ahead of the arm
    const double ahead = dir * (cal_ref_ - q_[a]);
    if (ahead < 1.5 * c.stall_error) cal_ref_ += dir * c.speed * p_.period;
    r.q[a] = cal_ref_;
    r.qd[a] = ahead < 1.5 * c.stall_error ? dir * c.speed : 0.0;
    tau_max[a] = std::min(tau_max[a], c.torque);
    // blocked: the reference is well ahead and the arm has not moved (beyond pot noise) for a while
    if (std::abs(q_[a] - cal_anchor_) > c.stall_motion || ahead <= c.stall_error)
    {
      cal_anchor_ = q_[a];
      cal_rest_ = 0;
    }
    else
    {
      ++cal_rest_;
    }
    if (cal_rest_ > c.settle_cycles)
    {
      int& n = cal_data_.n[a][cal_stop_];
      if (n < kMaxCalSamples) cal_data_.counts[a][cal_stop_][n++] = pot_[a];
      if (n >= std::min(c.samples, kMaxCalSamples))
      {
        ++cal_stop_;
        cal_ref_ = q_[a];
        cal_t0_ = t;
        cal_rest_ = 0;
      }
    }
  }
  else
  {
    // back to the middle of the travel (in the present calibration's angles), 3x the seek speed
    const double mid = 0.5 * (dyn_.limit(a).lower + dyn_.limit(a).upper);
    const double step = 3.0 * c.speed * p_.period;
    const double d = mid - cal_ref_;
    cal_ref_ += std::abs(d) <= step ? d : (d > 0 ? step : -step);
    r.q[a] = cal_ref_;
    r.qd[a] = std::abs(d) <= step ? 0.0 : (d > 0 ? 3.0 * c.speed : -3.0 * c.speed);
    if (std::abs(d) <= step && std::abs(q_[a] - mid) < 0.05)
    {
      hold_[a] = mid;
      if (a == 0)
      {
        cal_arm_ = 1;
        cal_stop_ = 0;
        cal_ref_ = q_[1];
        cal_t0_ = t;
        cal_rest_ = 0;
      }
      else
      {
        Event ev;
        ev.type = Event::kCalibrationData;
        ev.id = cal_id_;
        pushEvent(ev);
        mode_ = Mode::kHold;
      }
    }
  }
}

void Controller::reference(double t, Reference& r)
{
  r = Reference();
  switch (mode_)
  {
    case Mode::kIdle:
      r.q = q_;
      break;
    case Mode::kHold:
      r.q = hold_;
      break;
    case Mode::kMove:
    {
      const double x = std::max(0.0, std::min(1.0, (t - move_t0_) / move_T_));
      // minimum jerk: p = p0 + d (10 x^3 - 15 x^4 + 6 x^5)
      const double sp = x * x * x * (10 - 15 * x + 6 * x * x);
      const double sv = 30 * x * x * (1 - x) * (1 - x) / move_T_;
      const double sa = 60 * x * (1 - 3 * x + 2 * x * x) / (move_T_ * move_T_);
      for (int j = 0; j < 2; ++j)
      {
        const double d = move_to_[j] - move_from_[j];
        r.q[j] = move_from_[j] + d * sp;
        r.qd[j] = d * sv;
        r.qdd[j] = d * sa;
      }
      if (x >= 1.0)
      {
        hold_ = move_to_;
        mode_ = Mode::kHold;
        r = Reference();
        r.q = hold_;
      }
      break;
    }
    case Mode::kScript:
      if (t < script_t0_)
      {
        r.q = hold_;
        break;
      }
      script_started_ = true;
      r = script_->evaluate(script_->startTime() + (t - script_t0_));
      if (t - script_t0_ >= script_->duration())
      {
        hold_ = r.q;
        r.qd = { { 0, 0 } };
        r.qdd = { { 0, 0 } };
        Event ev;
        ev.type = Event::kScriptDone;
        ev.id = script_id_;
        pushEvent(ev);
        ev.type = Event::kRetired;
        ev.script = script_;
        pushEvent(ev);
        script_ = nullptr;
        mode_ = Mode::kHold;
      }
      break;
    case Mode::kCalibrate:
      break;  // calibrationStep
  }
}

void Controller::step(const CycleInput& in, skater_can::CommandFrame& cmd, CycleRecord& rec)
{
  ++cycle_;
  last_ref_time_ = in.time;
  sensor_dt_ += in.dt;
  // 1. sensors -> joint angles, velocities (a sample that fails the plausibility checks latches
  //    sensor_jump and never reaches the velocity estimates or the feed-forward)
  sensor_causes_ = 0;
  bool jumped = false;
  if (in.have_sensor && have_state_)
    for (int j = 0; j < 2; ++j)
      if (checks_.jump(j, in.sensor.pot[j], std::abs(maps_[j].gain), sensor_dt_, qd_[j], p_.gains[j].tau_max,
                       joint_inertia_[j] > 0.0 ? joint_inertia_[j] : 1.0))
        jumped = true;
  if (jumped)
  {
    // the safety checks see the reading (pot range, limits, tracking name what it says), the
    // estimators never do: restarted at it, zero velocity; the fault zeroes the motors now
    sensor_causes_ |= fault::kSensorJump;
    pot_ = in.sensor.pot;
    restartEstimators();
    checks_.reset();
    sensor_dt_ = 0.0;
  }
  else if (in.have_sensor)
  {
    pot_ = in.sensor.pot;
    enc_count_ = in.encoder_count;
    const double psi3 = 2.0 * M_PI * static_cast<double>(enc_count_) / p_.encoder_counts_per_rev;
    for (int j = 0; j < 2; ++j) q_[j] = maps_[j].angle(pot_[j]);
    if (!have_state_)
    {
      for (int j = 0; j < 2; ++j)
      {
        vel_[j].reset(q_[j]);
        vel_slow_[j].reset(q_[j]);
      }
      q_lp_ = q_;
      vel_free_.reset(psi3);
      hold_ = q_;
      last_ref_.q = q_;
      have_state_ = true;
    }
    else
    {
      // low-pass coefficient for this sample interval (recomputed only when it changes: a
      // missed frame doubles it)
      if (sensor_dt_ != lp_dt_)
      {
        lp_dt_ = sensor_dt_;
        lp_a_ = 1.0 - std::exp(-2.0 * M_PI * p_.hold.filter_hz * sensor_dt_);
      }
      const double a = lp_a_;
      for (int j = 0; j < 2; ++j)
      {
        qd_[j] = vel_[j].update(q_[j], sensor_dt_);
        // slow estimate: the filtered differentiator on the low-passed angle (second order:
        // on the raw angle its high-frequency gain would pass the pots' noise at 0.03 rad/s)
        q_lp_[j] += a * (q_[j] - q_lp_[j]);
        qd_slow_[j] = vel_slow_[j].update(q_lp_[j], sensor_dt_);
      }
      psi3_dot_ = vel_free_.update(psi3, sensor_dt_);
      // stuck: the torque applied over this interval would have moved a healthy arm
      const bool driven = (mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript) &&
                          safety_.latched() == 0;
      for (int j = 0; j < 2; ++j)
        if (driven && checks_.stuck(j, pot_[j], std::abs(maps_[j].gain), sensor_dt_, applied_tau_[j] - still_tau_[j],
                                    qd_[j], joint_inertia_[j]))
          sensor_causes_ |= fault::kSensorStuck;
      if (!driven) checks_.resetStuck();
    }
    psi3_ = psi3;
    sensor_dt_ = 0.0;
  }
  // 2. reference
  Reference r;
  std::array<double, 2> tau_max{ { p_.gains[0].tau_max, p_.gains[1].tau_max } };
  if (mode_ == Mode::kCalibrate) calibrationStep(in.time, r, tau_max);
  else reference(in.time, r);
  const bool tracking = mode_ == Mode::kHold || mode_ == Mode::kMove || mode_ == Mode::kScript;
  // 3. control law with the rig's feed-forward (equivalent control)
  std::array<SlidingModeOutput, 2> out;
  {
    Eigen::Vector2d qdd_r;
    for (int j = 0; j < 2; ++j) qdd_r(j) = r.qdd[j] + p_.gains[j].lambda * (r.qd[j] - qd_[j]);
    Eigen::Vector2d red;
    const Vec3 q3(psi3_, q_[0], q_[1]), qd3(psi3_dot_, qd_[0], qd_[1]);  // (psi3, psi1, psi2)
    Eigen::Vector2d tau_eq = dyn_.armTorques(q3, qd3, qdd_r, 0.0, &red);
    // what arm j needs to stay still while the other follows its reference (the body's and the
    // other arm's reaction): the stuck check counts only the torque beyond it
    for (int j = 0; j < 2; ++j)
    {
      Eigen::Vector2d a(r.qdd[0], r.qdd[1]);
      a(j) = 0.0;
      still_tau_[j] = dyn_.armTorques(q3, Vec3(psi3_dot_, j == 0 ? 0.0 : qd_[0], j == 1 ? 0.0 : qd_[1]), a, 0.0)(j);
    }
    if (!p_.feed_forward) tau_eq.setZero();
    for (int j = 0; j < 2; ++j)
    {
      SlidingModeGains g = p_.gains[j];
      g.tau_max = tau_max[j];
      out[j] = slidingModeLaw(g, r.q[j], r.qd[j], q_[j], qd_[j], tau_eq(j), red(j));
      joint_inertia_[j] = red(j);
    }
  }
  // 3b. quiet hold: an arm settled on its hold reference gets a soft PD on filtered signals
  for (int j = 0; j < 2; ++j)
  {
    const double e_lp = r.q[j] - q_lp_[j], e = std::abs(e_lp);
    if (mode_ != Mode::kHold || !(p_.hold.quiet_band > 0.0) || (quiet_[j] && e > p_.hold.wake_band))
    {
      quiet_[j] = false;
      quiet_count_[j] = 0;
    }
    else if (!quiet_[j])
    {
      const bool settled = e < p_.hold.quiet_band && std::abs(qd_slow_[j]) < p_.hold.quiet_velocity;
      quiet_count_[j] = settled ? quiet_count_[j] + 1 : 0;
      quiet_[j] = settled && quiet_count_[j] >= std::max(1, p_.hold.settle_cycles);
    }
    if (quiet_[j])
    {
      out[j].tau_eq = 0.0;
      out[j].tau_fb = joint_inertia_[j] * (p_.hold.stiffness * e_lp - p_.hold.damping * qd_slow_[j]);
      out[j].tau = std::max(-tau_max[j], std::min(tau_max[j], out[j].tau_fb));
      out[j].saturated = false;
    }
  }
  // 4. safety (latches and zeroes the motors in this cycle)
  SafetyInput si;
  si.frame_received = in.have_sensor || in.stale_sensor;
  si.sequence_ok = in.have_sensor;
  si.pot_counts = { { double(pot_[0]), double(pot_[1]) } };
  si.q = q_;
  si.q_d = r.q;
  si.tracking_active = tracking && have_state_;
  for (int j = 0; j < 2; ++j)
  {
    // the allowance shrinks back to the band as soon as the reference is inside it
    const double lo = dyn_.limit(j).lower + p_.safety.limit_margin, hi = dyn_.limit(j).upper - p_.safety.limit_margin;
    if (r.q[j] >= lo) allow_lo_[j] = 1e300;
    if (r.q[j] <= hi) allow_hi_[j] = -1e300;
  }
  si.allow_lo = allow_lo_;
  si.allow_hi = allow_hi_;
  si.limits_active = mode_ != Mode::kCalibrate && have_state_;
  const bool box_fault = in.box_fault;  // RtLoop combines the sensor flags, Heartbeat and Emergency
  si.box_fault = box_fault && !startup_ && clear_fault_left_ == 0;
  si.bus_off = in.bus_off;
  si.estop_request = estop_request_;
  estop_request_ = false;
  si.other_causes = sensor_causes_ | in.link_faults;
  const uint32_t latched = safety_.update(si);
  if (reset_pending_)
  {
    if (!box_fault && safety_.reset())
    {
      reset_pending_ = false;
      Event ev;
      ev.type = Event::kAccepted;
      ev.id = reset_id_;
      pushEvent(ev);
    }
    else if (clear_fault_left_ == 0)
    {
      reset_pending_ = false;
      Event ev;
      ev.type = Event::kRejected;
      ev.code = Event::kCausepresent;
      ev.id = reset_id_;
      ev.faults = safety_.causes() | (box_fault ? fault::kBoxFault : 0U);
      pushEvent(ev);
    }
  }
  if (latched & ~last_faults_)
  {
    Event ev;
    ev.type = Event::kFault;
    ev.faults = latched;
    pushEvent(ev);
  }
  last_faults_ = safety_.latched();
  if (safety_.latched())
  {
    retireScript();
    mode_ = Mode::kIdle;
    quiet_ = { { false, false } };
    quiet_count_ = { { 0, 0 } };
  }
  const bool enable = mode_ != Mode::kIdle && safety_.latched() == 0 && have_state_;
  // 5. command frame (RtLoop's DriverLink assigns the sequence number)
  cmd = skater_can::CommandFrame();
  cmd.enable = enable;
  cmd.estop = (safety_.latched() & fault::kEstop) != 0 && !reset_pending_;  // a reset releases it
  cmd.clear_fault = !enable && !cmd.estop && clear_fault_left_ > 0;
  if (clear_fault_left_ > 0) --clear_fault_left_;
  if (clear_fault_left_ == 0) startup_ = false;
  for (int j = 0; j < 2; ++j)
  {
    cmd.setpoint[j] = enable ? torqueToDac(out[j].tau, quiet_[j] ? qd_slow_[j] : qd_[j]) : 0;
    // what the motor gets from those counts (the supply clamp included): tau = Kt (V - Ke w) / R
    const MotorParams& m = p_.motor;
    const double w = quiet_[j] ? qd_slow_[j] : qd_[j];
    applied_tau_[j] = enable ? m.torque_constant *
                                   (cmd.setpoint[j] * skater_can::kDacVoltsPerCount * m.amp_gain - m.back_emf * w) /
                                   m.resistance
                             : 0.0;
  }
  last_ref_ = r;
  // 6. record
  rec.cycle = cycle_;
  rec.time = in.time;
  rec.mode = mode_;
  rec.faults = safety_.latched();
  rec.causes = safety_.causes();
  rec.have_sensor = in.have_sensor;
  rec.seq_sent = cmd.seq;
  rec.seq_echo = in.sensor.seq_echo;
  rec.pot = pot_;
  rec.encoder = enc_count_;
  rec.q = q_;
  rec.qd = qd_;
  rec.q_d = r.q;
  rec.qd_d = r.qd;
  rec.qdd_d = r.qdd;
  for (int j = 0; j < 2; ++j)
  {
    rec.e[j] = out[j].e;
    rec.s[j] = out[j].s;
    rec.tau_eq[j] = out[j].tau_eq;
    rec.tau[j] = enable ? out[j].tau : 0.0;
    rec.dac[j] = cmd.setpoint[j];
    rec.quiet[j] = quiet_[j];
  }
  rec.psi3 = psi3_;
  rec.psi3_dot = psi3_dot_;
  rec.script_time = (mode_ == Mode::kScript && script_started_) ? in.time - script_t0_ : -1.0;
}

}  // namespace skater_driver
