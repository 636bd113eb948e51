// Parameter reading and validation (config.h).
#include "skater_driver/config.h"

#include <skater_can/protocol.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace skater_driver
{
namespace
{
std::string num(double v)
{
  return skater_params::formatNumber(v);
}
}  // namespace

DriverConfig DriverConfig::load(const skater_params::ParamReader& r, const skater_description::Rig& rig)
{
  std::array<skater_description::JointLimits, 2> limits;
  for (int j = 0; j < 2; ++j)
  {
    const auto it = rig.limits.find(rig.joint_names[j]);
    if (it == rig.limits.end())
      throw ConfigError("robot description has no limits for joint '" + rig.joint_names[j] + "'");
    limits[j] = it->second;
  }
  DriverConfig c;
  c.bus = r.str("bus", c.bus);
  if (c.bus.empty())
    throw ConfigError("parameter '" + r.resolve("bus") +
                      "' is empty; give e.g. vcan0 or udp://127.0.0.1:20001?local=20000");
  const std::string clock = r.str("clock", "realtime");
  if (clock != "realtime" && clock != "lockstep")
    throw ConfigError("parameter '" + r.resolve("clock") + "' = '" + clock + "' must be 'realtime' or 'lockstep'");
  LoopConfig& l = c.loop;
  l.lockstep = clock == "lockstep";
  const double rate = r.real("rate", skater_can::kCommandRate, 100.0, 10000.0, "Hz");
  l.period = 1.0 / rate;
  // lockstep runs flat out, paced by the box: SCHED_FIFO there would starve the machine
  l.sched_fifo = r.boolean("sched_fifo", !l.lockstep);
  l.priority = r.integer("rt_priority", l.priority, 1, 99);
  l.cpu = r.integer("cpu", l.cpu, -1, 1023);
  l.lock_memory = r.boolean("lock_memory", l.lock_memory);
  l.spin_us = r.real("spin_us", l.spin_us, 0.0, 0.9e6 * l.period, "us");
  l.lockstep_timeout = r.real("lockstep_timeout", l.lockstep_timeout, 1e-4, 60.0, "s");
  l.gated = r.boolean("lockstep_gated", l.gated);
  if (l.gated && !l.lockstep)
    throw ConfigError("parameter '" + r.resolve("lockstep_gated") + "' = true needs '" + r.resolve("clock") +
                      "' = lockstep (a real-time clock cannot stand still)");

  ControllerParams& p = c.controller;
  p.period = l.period;
  for (int j = 0; j < 2; ++j)
  {
    const std::string pre = std::string("gains/");
    SlidingModeGains& g = p.gains[j];
    g.lambda = r.real(pre + "lambda", g.lambda, 0.1, 0.5 * rate, "1/s");
    g.phi = r.real(pre + "phi", g.phi, 1e-4, 100.0, "rad/s");
    g.k_switch = r.real(pre + "k_switch", g.k_switch, 0.0, 1e5, "rad/s^2");
    g.k_pe = r.real(pre + "k_pe", g.k_pe, 0.0, 1e6, "1/s^2");
    g.tau_max = r.real(pre + "tau_max", limits[j].effort, 1e-4, limits[j].effort, "N m (URDF effort)");
  }
  p.feed_forward = r.boolean("feed_forward", p.feed_forward);
  p.velocity_cutoff_hz = r.real("velocity_cutoff_hz", p.velocity_cutoff_hz, 0.1, 0.45 * rate, "Hz");
  p.free_velocity_cutoff_hz = r.real("free_velocity_cutoff_hz", p.free_velocity_cutoff_hz, 0.1, 0.45 * rate, "Hz");
  p.motor.torque_constant = r.real("motor/torque_constant", p.motor.torque_constant, 1e-5, 10.0, "N m/A");
  p.motor.back_emf = r.real("motor/back_emf", p.motor.back_emf, 0.0, 10.0, "V s/rad");
  p.motor.resistance = r.real("motor/resistance", p.motor.resistance, 1e-3, 1e3, "ohm");
  p.motor.amp_gain = r.real("motor/amp_gain", p.motor.amp_gain, 1e-3, 1e3, "V/V");
  p.motor.supply_voltage = r.real("motor/supply_voltage", p.motor.supply_voltage, 0.1, 1e3, "V");
  p.motor.rotor_inertia = r.real("motor/rotor_inertia", p.motor.rotor_inertia, 0.0, 1e-3, "kg m^2");
  try
  {
    p.motor.validate(r.resolve("motor") + "/");
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError(e.what());
  }
  p.encoder_counts_per_rev = r.integer("encoder_counts_per_rev", p.encoder_counts_per_rev, 4, 100000000);
  p.clear_fault_cycles = r.integer("clear_fault_cycles", p.clear_fault_cycles, 1, 100000);

  SafetyConfig& s = p.safety;
  s.max_missed_frames = r.integer("safety/max_missed_frames", s.max_missed_frames, 0, 100000);
  s.max_sequence_errors = r.integer("safety/max_sequence_errors", s.max_sequence_errors, 0, 100000);
  s.tracking_error_max = r.real("safety/tracking_error_max", s.tracking_error_max, 1e-3, 3.0, "rad");
  s.limit_margin = r.real("safety/limit_margin", s.limit_margin, 0.0, 0.5, "rad");
  p.pot_range_slack = r.real("safety/pot_range_slack", p.pot_range_slack, 0.0, 1.0, "rad");
  // trusting the box (doc/driver.md): the link's heartbeat and encoder rules, the pot checks
  l.link.max_missed = std::max(1, s.max_missed_frames);
  l.link.heartbeat_timeout =
      std::chrono::nanoseconds(static_cast<int64_t>(r.real("safety/heartbeat_timeout", 0.3, 0.15, 10.0, "s") * 1e9));
  const double free_speed = r.real("safety/max_free_speed", 30.0, 0.1, 1000.0, "rad/s");
  l.link.encoder_max_rate = free_speed * p.encoder_counts_per_rev / (2.0 * M_PI);
  SensorCheckParams& sc = p.sensor_checks;
  sc.jump_slack_counts = r.real("safety/pot_jump_counts", sc.jump_slack_counts, 1.0, 4095.0, "counts");
  sc.stuck_counts = r.real("safety/stuck_counts", sc.stuck_counts, 3.0, 4095.0, "counts");
  sc.stuck_torque_floor = r.real("safety/stuck_torque_floor", sc.stuck_torque_floor, 0.0, 10.0, "N m");
  sc.rest_velocity = r.real("safety/rest_velocity", sc.rest_velocity, 1e-4, 10.0, "rad/s");

  ScriptLimits& sl = c.script;
  sl.joint = limits;
  sl.position_margin =
      r.real("script/position_margin", sl.position_margin, s.limit_margin, 1.0, "rad (>= safety/limit_margin)");
  sl.max_velocity = r.real("script/max_velocity", std::min(6.0, limits[0].velocity), 1e-3,
                           std::min(limits[0].velocity, limits[1].velocity), "rad/s (URDF velocity)");
  sl.max_acceleration = r.real("script/max_acceleration", sl.max_acceleration, 1e-3, 1e5, "rad/s^2");
  sl.start_tolerance = r.real("script/start_tolerance", sl.start_tolerance, 1e-4, 1.0, "rad");
  sl.max_duration = r.real("script/max_duration", sl.max_duration, 0.01, 86400.0, "s");
  sl.sample_period = l.period;
  p.script = sl;  // moves and script starts: the same limits as the scripts (joint limits: the rig)
  p.hold.quiet_band = r.real("hold/quiet_band", p.hold.quiet_band, 0.0, 0.1, "rad (0: off)");
  p.hold.wake_band =
      r.real("hold/wake_band", 2.0 * p.hold.quiet_band, p.hold.quiet_band, 0.2, "rad (>= hold/quiet_band)");
  p.hold.quiet_velocity = r.real("hold/quiet_velocity", p.hold.quiet_velocity, 1e-5, 1.0, "rad/s");
  p.hold.stiffness = r.real("hold/stiffness", p.hold.stiffness, 0.0, 1e4, "1/s^2");
  p.hold.damping = r.real("hold/damping", p.hold.damping, 1e-3, 0.5 * rate, "1/s");
  p.hold.filter_hz = r.real("hold/filter_hz", p.hold.filter_hz, 0.1, 0.45 * rate, "Hz");
  p.hold.settle_cycles =
      std::max(1, static_cast<int>(std::lround(r.real("hold/settle_time", 0.1, 1.0 / rate, 10.0, "s") * rate)));
  if (p.hold.quiet_band > 0.0)
  {
    // The soft PD acts on the low-passed angle and the twice-filtered velocity (w = 2 pi
    // filter_hz): s^4 + 2w s^3 + w^2 s^2 + (k w + c w^2) s + k w^2. Routh: stable iff
    // b = w^2 - k/2 - c w/2 > 0 and b (k + c w) > 2 k w^2 (doc/control.md 3a).
    const double w = 2.0 * M_PI * p.hold.filter_hz, k = p.hold.stiffness, c = p.hold.damping;
    const double b = w * w - 0.5 * k - 0.5 * c * w;
    if (!(b > 0.0 && b * (k + c * w) > 2.0 * k * w * w))
      throw ConfigError("parameters '" + r.resolve("hold/stiffness") + "' = " + num(k) + ", '" +
                        r.resolve("hold/damping") + "' = " + num(c) + " with '" + r.resolve("hold/filter_hz") +
                        "' = " + num(p.hold.filter_hz) +
                        " Hz make the quiet hold unstable (need w^2 - k/2 - c w/2 > 0 and (w^2 - k/2 - c w/2)(k + c w) "
                        "> 2 k w^2, "
                        "w = 2 pi filter_hz = " +
                        num(w) + " rad/s): lower them or raise filter_hz");
  }

  CalibrationParams& cp = p.calibration;
  cp.speed = r.real("calibration/speed", cp.speed, 0.01, 3.0, "rad/s");
  cp.torque = r.real("calibration/torque", cp.torque, 1e-3, limits[0].effort, "N m");
  cp.stall_error = r.real("calibration/stall_error", cp.stall_error, 0.01, 1.0, "rad");
  cp.stall_motion = r.real("calibration/stall_motion", cp.stall_motion, 1e-4, 0.5, "rad");
  cp.settle_cycles = r.integer("calibration/settle_cycles", cp.settle_cycles, 1, 100000);
  cp.samples = r.integer("calibration/samples", cp.samples, 2, kMaxCalSamples);
  cp.timeout = r.real("calibration/timeout", cp.timeout, 0.1, 600.0, "s");
  c.calibration_file = r.str("calibration_file", c.calibration_file);

  const double pg = r.real("pot/gain", 5.93 / skater_can::kAdcMax,  // nominal pot span over the 12-bit ADC (DBC)
                           -1.0, 1.0, "rad/count");
  if (pg == 0.0)
    throw ConfigError("parameter '" + r.resolve("pot/gain") + "' = 0 must be non-zero");
  const double po = r.real("pot/offset", 0.2, -10.0, 10.0, "rad");
  for (auto& m : c.nominal_pot)
  {
    m.gain = pg;
    m.offset = po;
  }
  c.joint_states_rate = r.real("joint_states_rate", c.joint_states_rate, 1.0, rate, "Hz");
  c.controller_state_rate = r.real("controller_state_rate", c.controller_state_rate, 1.0, rate, "Hz");
  c.progress_rate = r.real("progress_rate", c.progress_rate, 0.1, 1000.0, "Hz");
  c.record_seconds = r.real("record_seconds", c.record_seconds, 1.0, 600.0, "s");
  c.loop.record_queue = static_cast<std::size_t>(rate * 4.0);
  c.data_dir = r.str("data_dir", c.data_dir);
  c.script_topic = r.str("script_topic", c.script_topic);
  if (c.script_topic.empty())
    throw ConfigError("parameter '" + r.resolve("script_topic") + "' is empty");
  c.run_on_receive = r.boolean("run_on_receive", c.run_on_receive);
  return c;
}

}  // namespace skater_driver
