// The driver's /diagnostics (driver_diagnostics.h).
#include "driver_diagnostics.h"

namespace skater_driver
{
DriverDiagnostics::DriverDiagnostics(diagnostic_updater::Updater& updater, const DriverConfig& cfg, const RtLoop& loop,
                                     const Recorder& recorder, const CalibrationProcedure& calibration)
  : cfg_(cfg), loop_(loop), recorder_(recorder), calibration_(calibration)
{
  updater.add("loop", this, &DriverDiagnostics::loop);
  updater.add("can", this, &DriverDiagnostics::can);
  updater.add("safety", this, &DriverDiagnostics::safety);
  updater.add("calibration", this, &DriverDiagnostics::calibration);
}

void DriverDiagnostics::loop(diagnostic_updater::DiagnosticStatusWrapper& s)
{
  const TimingStats& t = loop_.timing();
  const auto w = t.wake_latency.snapshot();
  const auto c = t.compute.snapshot();
  SchedulingReport sched;
  {
    std::lock_guard<std::mutex> l(sched_mutex_);
    sched = sched_;
  }
  if (!loop_.running())
    s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "loop not running");
  else if (sched.ready && !sched.ok)
    s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "scheduling cannot hold the loop's rate (see 'scheduling "
                                                       "check')");
  else if (!cfg_.loop.lockstep && (!loop_.rtGranted() || !loop_.memoryLocked()))
    s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "SCHED_FIFO or mlockall refused");
  else
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  s.add("mode", cfg_.loop.lockstep ? "lockstep" : "realtime");
  s.add("sched_fifo", loop_.rtGranted());
  s.add("mlockall", loop_.memoryLocked());
  s.add("cycles", loop_.cycles());
  s.add("wake latency p50 [us]", w.percentile(0.5));
  s.add("wake latency p99 [us]", w.percentile(0.99));
  s.add("wake latency p99.9 [us]", w.percentile(0.999));
  s.add("wake latency max [us]", w.max_us);
  s.add("late cycles", t.late.load());
  s.add("skipped deadlines", t.skipped.load());
  s.add("overruns", t.overruns.load());
  s.add("compute p99 [us]", c.percentile(0.99));
  s.add("compute max [us]", c.max_us);
  s.add("records dropped", loop_.counters().records_dropped.load());
  s.add("warnings", loop_.warnings());
  s.add("scheduling check", sched.ready ? sched.text : std::string("measuring the first cycles"));
}

void DriverDiagnostics::setScheduling(const SchedulingReport& r)
{
  std::lock_guard<std::mutex> l(sched_mutex_);
  sched_ = r;
}

void DriverDiagnostics::can(diagnostic_updater::DiagnosticStatusWrapper& s)
{
  const skater_can::BusStats b = loop_.busStats();
  const LoopCounters& c = loop_.counters();
  if (b.is_bus_off || b.is_down)
    s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, b.is_bus_off ? "bus-off" : "interface down");
  else
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  s.add("bus", cfg_.bus);
  s.add("tx frames", b.tx_frames);
  s.add("tx ENOBUFS", b.tx_enobufs);
  s.add("tx errors", b.tx_errors);
  s.add("rx frames", b.rx_frames);
  s.add("rx errors", b.rx_errors);
  s.add("error frames", b.error_frames);
  s.add("bus-off events", b.bus_off);
  s.add("sensor frames", c.sensor_frames.load());
  s.add("stale/out-of-sequence sensor frames", c.stale_frames.load());
  s.add("decode errors", c.decode_errors.load());
  s.add("heartbeats", c.heartbeats.load());
  s.add("box state", int(c.box_state.load()));
  s.add("box fault flags", int(c.box_fault_flags.load()));
  s.add("box protocol version", int(c.box_version.load()));
  s.add("box resets seen", c.box_resets.load());
  s.add("foreign Commands on the bus", c.foreign_commands.load());
  s.add("encoder jumps (re-homed)", c.encoder_jumps.load());
  s.add("encoder counts re-homed", c.encoder_rehomed.load());
  s.add("datagrams from strangers (dropped)", b.rx_foreign);
  if (b.rx_foreign)
    s.add("last stranger", skater_can::foreignPeerName(b));
}

void DriverDiagnostics::safety(diagnostic_updater::DiagnosticStatusWrapper& s)
{
  CycleRecord r;
  recorder_.latest(r);
  if (r.faults & fault::kEstop)
    s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "e-stop");
  else if (r.faults)
    s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "fault latched: " + faultNames(r.faults));
  else
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, std::string("ok, ") + modeName(r.mode));
  s.add("latched", faultNames(r.faults));
  s.add("causes present", faultNames(r.causes));
  s.add("estop", (r.faults & fault::kEstop) != 0);
  s.add("sensor frame this cycle", r.have_sensor);
  s.add("mode", modeName(r.mode));
}

void DriverDiagnostics::calibration(diagnostic_updater::DiagnosticStatusWrapper& s)
{
  const PotCalibration cal = calibration_.current();
  if (cal.fitted)
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, "calibrated");
  else
    s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "nominal potentiometer map (not calibrated)");
  for (int a = 0; a < 2; ++a)
  {
    const std::string p = a == 0 ? "arm1 " : "arm2 ";
    s.add(p + "gain [rad/count]", cal.arm[a].gain);
    s.add(p + "offset [rad]", cal.arm[a].offset);
    s.add(p + "residual [rad]", cal.arm[a].residual);
  }
  s.add("file", cfg_.calibration_file);
}

}  // namespace skater_driver
