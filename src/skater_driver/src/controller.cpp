// The monitor's per-cycle pipeline (controller.h).
#include "skater_driver/controller.h"

#include "skater_driver/feed_forward.h"

#include <algorithm>
#include <cmath>

namespace skater_driver
{
const char* modeName(Mode m)
{
  switch (m)
  {
    case Mode::kIdle:
      return "idle";
    case Mode::kHold:
      return "hold";
    case Mode::kMove:
      return "move";
    case Mode::kScript:
      return "script";
    case Mode::kCalibrate:
      return "calibrate";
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

EstimatorParams estimatorParams(const ControllerParams& p)
{
  EstimatorParams e;
  e.velocity_cutoff_hz = p.velocity_cutoff_hz;
  e.free_velocity_cutoff_hz = p.free_velocity_cutoff_hz;
  e.slow_cutoff_hz = p.hold.filter_hz;
  e.encoder_counts_per_rev = p.encoder_counts_per_rev;
  e.checks = p.sensor_checks;
  return e;
}

std::array<skater_description::JointLimits, 2> armLimits(const RigDynamics& dyn)
{
  return { { dyn.limit(0), dyn.limit(1) } };
}
}  // namespace

Controller::Controller(const skater_description::Rig& rig, const ControllerParams& p, const PotCalibration& cal)
  : dyn_(rig, skater_description::InertiaMode::kPinned, p.motor.rotor_inertia)
  , p_(p)
  , motor_(p.motor)
  , safety_(withLimits(p.safety, dyn_))
  , reset_(p.clear_fault_cycles)
  , est_(estimatorParams(p), cal.arm)
  , quiet_(p.hold)
  , cal_(p.calibration, armLimits(dyn_), p.period)
  , calibrated_(cal.fitted)
{
  p_.script.joint = armLimits(dyn_);
  applyMaps(cal.arm);
}

// ------------------------------------------------------------------------------------ events
void Controller::pushEvent(const Event& e)
{
  const std::size_t n = (ev_head_ + 1) % ev_.size();
  if (n == ev_tail_)
    return;  // full: the loop drains every cycle, cannot happen in practice
  ev_[ev_head_] = e;
  ev_head_ = n;
}

void Controller::pushEvent(Event::Type type, uint32_t id, Event::Code code, uint32_t faults)
{
  Event e;
  e.type = type;
  e.id = id;
  e.code = code;
  e.faults = faults;
  pushEvent(e);
}

bool Controller::popEvent(Event& e)
{
  if (ev_tail_ == ev_head_)
    return false;
  e = ev_[ev_tail_];
  ev_tail_ = (ev_tail_ + 1) % ev_.size();
  return true;
}

void Controller::retireScript()
{
  if (!script_.active())
    return;
  Event re;
  re.type = Event::kRetired;
  re.id = script_.id();
  re.script = script_.release();
  pushEvent(re);
}

// ------------------------------------------------------------------------------------ state
void Controller::applyMaps(const std::array<PotMap, 2>& maps)
{
  SafetyConfig c = safety_.config();
  for (int j = 0; j < 2; ++j)
  {
    const double a = maps[j].counts(dyn_.limit(j).lower - p_.pot_range_slack);
    const double b = maps[j].counts(dyn_.limit(j).upper + p_.pot_range_slack);
    c.pot_counts[j] = { { std::max(0.5, std::min(a, b)),
                          std::min(double(skater_can::kAdcMax) - 0.5, std::max(a, b)) } };
  }
  safety_.configure(c);
  est_.setMaps(maps);
  if (est_.ready())
    quiet_.wake();  // settle again on the new map
}

void Controller::enterHold()
{
  if (!tracking())
    allowance_.allowFrom(est_.q());
  hold_ = referenceStart();
  mode_ = Mode::kHold;
}

void Controller::holdHere()
{
  hold_ = est_.q();
  allowance_.allowFrom(est_.q());
  mode_ = Mode::kHold;
}

// ------------------------------------------------------------------------------------ requests
Event::Code Controller::refusal(bool needs_state) const
{
  if (safety_.latched())
    return Event::kFaultLatched;
  if (mode_ == Mode::kCalibrate)
    return Event::kBusy;
  if (mode_ == Mode::kScript)
    return Event::kScriptRunning;
  if (needs_state && !est_.ready())
    return Event::kNotCalibrated;
  return Event::kOk;
}

void Controller::handle(const Request& r)
{
  Event::Code refused = Event::kOk;
  switch (r.type)
  {
    case Request::kNone:
      return;
    case Request::kEstop:
      estop_request_ = true;
      break;  // latched (motors zeroed) in this cycle's step()
    case Request::kReset:
      if (onReset(r))
        return;  // answered by step() once the latch clears or the attempt times out
      break;
    case Request::kDisable:
      retireScript();
      mode_ = Mode::kIdle;
      break;
    case Request::kHold:
      refused = onHold();
      break;
    case Request::kAbort:
      onAbort();
      break;
    case Request::kMove:
      refused = onMove(r);
      break;
    case Request::kRunScript:
      onRunScript(r);
      return;  // answers itself (and hands a refused script back)
    case Request::kCalibrate:
      refused = onCalibrate(r);
      break;
    case Request::kApplyCalibration:
      onApplyCalibration(r);
      break;
  }
  if (refused == Event::kOk)
    pushEvent(Event::kAccepted, r.id);
  else
    pushEvent(Event::kRejected, r.id, refused, safety_.latched());
}

bool Controller::onReset(const Request& r)
{
  if (!safety_.latched())
  {
    reset_.clearBox();  // also clear anything latched in the box
    return false;
  }
  reset_.request(r.id);
  return true;
}

Event::Code Controller::onHold()
{
  const Event::Code c = refusal(false);
  if (c == Event::kOk)
    enterHold();
  return c;
}

void Controller::onAbort()
{
  retireScript();
  if (mode_ == Mode::kCalibrate)
    holdHere();
  else if (mode_ != Mode::kIdle)
    enterHold();
}

Event::Code Controller::onMove(const Request& r)
{
  const Event::Code c = refusal(true);
  if (c != Event::kOk)
    return c;
  const std::array<double, 2> from = referenceStart();
  const MoveCheck m = checkMove(p_.script, from, r.target, r.duration);
  if (m.code == MoveCheck::kTooFast)
    return Event::kMoveTooFast;
  if (!m.ok())
    return Event::kBadTarget;
  retireScript();
  if (!tracking())
    allowance_.allowFrom(est_.q());
  move_.start(from, r.target, last_ref_time_, r.duration);
  mode_ = Mode::kMove;
  return Event::kOk;
}

void Controller::onRunScript(const Request& r)
{
  Event::Code c = refusal(true);
  if (c == Event::kOk && !r.script)
    c = Event::kBusy;
  if (c == Event::kOk)
  {
    const Reference s0 = r.script->evaluate(r.script->startTime());
    const std::array<double, 2>& from = referenceStart();
    for (int j = 0; j < 2; ++j)
      if (!(std::abs(s0.q[j] - from[j]) <= p_.script.start_tolerance))
        c = Event::kStartMismatch;
  }
  if (c != Event::kOk)
  {
    pushEvent(Event::kRejected, r.id, c, safety_.latched());
    if (!r.script)
      return;
    Event re;  // never used: hand it straight back
    re.type = Event::kRetired;
    re.id = r.id;
    re.script = r.script;
    pushEvent(re);
    return;
  }
  retireScript();
  enterHold();  // wait for the start time holding the current reference
  script_.start(r.script, r.id, r.start_time);
  mode_ = Mode::kScript;
  pushEvent(Event::kAccepted, r.id);
}

Event::Code Controller::onCalibrate(const Request& r)
{
  const Event::Code c = refusal(true);
  if (c != Event::kOk)
    return c;
  retireScript();
  hold_ = est_.q();
  cal_.start(r.id, last_ref_time_, est_.q());
  mode_ = Mode::kCalibrate;
  return Event::kOk;
}

void Controller::onApplyCalibration(const Request& r)
{
  applyMaps(r.maps);
  calibrated_ = true;
  if (mode_ == Mode::kIdle)
    return;
  retireScript();  // a running script is stopped and handed back (as by an abort)
  holdHere();
  last_ref_ = Reference();
  last_ref_.q = est_.q();
}

// ------------------------------------------------------------------------------------ pipeline
void Controller::step(const CycleInput& in, skater_can::CommandFrame& cmd, CycleRecord& rec)
{
  ++cycle_;
  last_ref_time_ = in.time;
  const uint32_t sensor_causes = estimate(in);
  Reference r;
  std::array<double, 2> tau_max{ { p_.gains[0].tau_max, p_.gains[1].tau_max } };
  reference(in.time, r, tau_max);
  const std::array<SlidingModeOutput, 2> out = law(r, tau_max);
  const bool enable = safety(in, r, sensor_causes);
  frame(enable, out, cmd);
  last_ref_ = r;
  record(in, r, out, cmd, enable, rec);
}

uint32_t Controller::estimate(const CycleInput& in)
{
  // the stuck check weighs the torque applied over the last interval beyond what would have kept
  // the arm still; a sample that fails the checks never reaches the estimates
  DriveState d;
  d.driven = tracking() && safety_.latched() == 0;
  for (int j = 0; j < 2; ++j)
  {
    d.tau_net[j] = applied_tau_[j] - still_tau_[j];
    d.tau_max[j] = p_.gains[j].tau_max;
  }
  d.inertia = joint_inertia_;
  const bool was_ready = est_.ready();
  const uint32_t causes = est_.update(in.have_sensor, in.sensor.pot, in.encoder_count, in.dt, d);
  if (!was_ready && est_.ready())
  {
    hold_ = est_.q();  // the first sample: the references start where the arms are
    last_ref_.q = est_.q();
  }
  return causes;
}

void Controller::reference(double t, Reference& r, std::array<double, 2>& tau_max)
{
  r = Reference();
  switch (mode_)
  {
    case Mode::kIdle:
      r.q = est_.q();
      break;
    case Mode::kHold:
      r.q = hold_;
      break;
    case Mode::kMove:
      if (move_.evaluate(t, r))
      {
        hold_ = move_.target();
        mode_ = Mode::kHold;
      }
      break;
    case Mode::kScript:
      if (script_.evaluate(t, hold_, r) == ScriptFollower::Phase::kDone)
      {
        hold_ = r.q;
        pushEvent(Event::kScriptDone, script_.id());
        retireScript();
        mode_ = Mode::kHold;
      }
      break;
    case Mode::kCalibrate:
      switch (cal_.step(t, est_.q(), est_.pot(), hold_, r, tau_max))
      {
        case CalibrationMotion::Status::kRunning:
          break;
        case CalibrationMotion::Status::kFailed:
          pushEvent(Event::kRejected, cal_.id(), Event::kCalibrationFailed);
          holdHere();
          break;
        case CalibrationMotion::Status::kDone:
          pushEvent(Event::kCalibrationData, cal_.id());
          mode_ = Mode::kHold;
          break;
      }
      break;
  }
}

std::array<SlidingModeOutput, 2> Controller::law(const Reference& r, const std::array<double, 2>& tau_max)
{
  const FeedForward ff = rigFeedForward(dyn_, p_.gains, r, est_.q(), est_.qd(), est_.psi3(), est_.psi3Dot());
  still_tau_ = ff.still_tau;
  joint_inertia_ = ff.inertia;
  std::array<SlidingModeOutput, 2> out;
  for (int j = 0; j < 2; ++j)
  {
    SlidingModeGains g = p_.gains[j];
    g.tau_max = tau_max[j];
    out[j] = slidingModeLaw(g, r.q[j], r.qd[j], est_.q()[j], est_.qd()[j], p_.feed_forward ? ff.tau_eq[j] : 0.0,
                            ff.inertia[j]);
  }
  // an arm settled on its hold reference gets a soft PD on filtered signals
  quiet_.apply(mode_ == Mode::kHold, r, est_.qLp(), est_.qdSlow(), joint_inertia_, tau_max, out);
  return out;
}

bool Controller::safety(const CycleInput& in, const Reference& r, uint32_t sensor_causes)
{
  SafetyInput si;
  si.frame_received = in.have_sensor || in.stale_sensor;
  si.sequence_ok = in.have_sensor;
  si.pot_counts = { { double(est_.pot()[0]), double(est_.pot()[1]) } };
  si.q = est_.q();
  si.q_d = r.q;
  si.tracking_active = tracking() && est_.ready();
  std::array<double, 2> lo, hi;
  for (int j = 0; j < 2; ++j)
  {
    lo[j] = dyn_.limit(j).lower + p_.safety.limit_margin;
    hi[j] = dyn_.limit(j).upper - p_.safety.limit_margin;
  }
  allowance_.update(r.q, lo, hi);
  si.allow_lo = allowance_.lo();
  si.allow_hi = allowance_.hi();
  si.limits_active = mode_ != Mode::kCalibrate && est_.ready();
  // RtLoop combines the sensor flags, Heartbeat and Emergency; believed once the box's own latch
  // has been cleared
  si.box_fault = in.box_fault && reset_.trustBox();
  si.bus_off = in.bus_off;
  si.estop_request = estop_request_;
  estop_request_ = false;
  si.other_causes = sensor_causes | in.link_faults;
  const uint32_t latched = safety_.update(si);
  switch (reset_.settle(in.box_fault, safety_))
  {
    case ResetHandshake::Outcome::kNone:
      break;
    case ResetHandshake::Outcome::kAccepted:
      pushEvent(Event::kAccepted, reset_.id());
      break;
    case ResetHandshake::Outcome::kRejected:
      pushEvent(Event::kRejected, reset_.id(), Event::kCausepresent, reset_.causes());
      break;
  }
  if (latched & ~last_faults_)
    pushEvent(Event::kFault, 0, Event::kOk, latched);
  last_faults_ = safety_.latched();
  if (safety_.latched())
  {
    retireScript();
    mode_ = Mode::kIdle;
    quiet_.wake();
  }
  return mode_ != Mode::kIdle && safety_.latched() == 0 && est_.ready();
}

void Controller::frame(bool enable, const std::array<SlidingModeOutput, 2>& out, skater_can::CommandFrame& cmd)
{
  // RtLoop's DriverLink assigns the sequence number
  cmd = skater_can::CommandFrame();
  cmd.enable = enable;
  cmd.estop = (safety_.latched() & fault::kEstop) != 0 && !reset_.pending();  // a reset releases it
  cmd.clear_fault = reset_.clearFaultBit(enable, cmd.estop);
  for (int j = 0; j < 2; ++j)
  {
    const double w = quiet_.quiet(j) ? est_.qdSlow()[j] : est_.qd()[j];
    cmd.setpoint[j] = enable ? motor_.dac(out[j].tau, w) : 0;
    applied_tau_[j] = enable ? motor_.torque(cmd.setpoint[j], w) : 0.0;
  }
}

void Controller::record(const CycleInput& in, const Reference& r, const std::array<SlidingModeOutput, 2>& out,
                        const skater_can::CommandFrame& cmd, bool enable, CycleRecord& rec) const
{
  rec.cycle = cycle_;
  rec.time = in.time;
  rec.mode = mode_;
  rec.faults = safety_.latched();
  rec.causes = safety_.causes();
  rec.have_sensor = in.have_sensor;
  rec.seq_sent = cmd.seq;
  rec.seq_echo = in.sensor.seq_echo;
  rec.pot = est_.pot();
  rec.encoder = est_.encoder();
  rec.q = est_.q();
  rec.qd = est_.qd();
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
    rec.quiet[j] = quiet_.quiet(j);
  }
  rec.psi3 = est_.psi3();
  rec.psi3_dot = est_.psi3Dot();
  rec.script_time = mode_ == Mode::kScript ? script_.elapsed(in.time) : -1.0;
}

}  // namespace skater_driver
