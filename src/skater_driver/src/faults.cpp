// Fault detectors and latch (faults.h).
#include "skater_driver/faults.h"

#include <algorithm>
#include <cmath>

namespace skater_driver
{
const char* faultName(uint32_t bit)
{
  switch (bit)
  {
    case fault::kMissingFrames:
      return "missing_frames";
    case fault::kSequence:
      return "sequence_mismatch";
    case fault::kPotRange:
      return "pot_out_of_range";
    case fault::kTracking:
      return "tracking_error";
    case fault::kCommandLimit:
      return "commanded_angle_limit";
    case fault::kMeasuredLimit:
      return "measured_angle_limit";
    case fault::kBoxFault:
      return "box_fault";
    case fault::kBusOff:
      return "bus_off";
    case fault::kEstop:
      return "estop";
    case fault::kHeartbeatLost:
      return "heartbeat_lost";
    case fault::kVersion:
      return "protocol_version";
    case fault::kBoxReset:
      return "box_reset";
    case fault::kForeignCommander:
      return "foreign_commander";
    case fault::kSensorJump:
      return "sensor_jump";
    case fault::kSensorStuck:
      return "sensor_stuck";
    default:
      return "";
  }
}

std::string faultNames(uint32_t bits)
{
  if (bits == 0)
    return "none";
  std::string s;
  for (uint32_t i = 0; i < 32; ++i)
  {
    const uint32_t b = 1U << i;
    if (!(bits & b))
      continue;
    if (!s.empty())
      s += ",";
    const char* n = faultName(b);
    s += *n ? n : ("bit" + std::to_string(i)).c_str();
  }
  return s;
}

const char* faultMeaning(uint32_t bit)
{
  switch (bit)
  {
    case fault::kMissingFrames:
      return "no sensor frame from the box for more than safety/max_missed_frames cycles (the box or its link "
             "stalled; in real time on a loaded machine the driver or the simulator missed its deadlines: give the "
             "driver SCHED_FIFO (README, real time without root) or run the simulator with clock:=lockstep)";
    case fault::kSequence:
      return "the box answered other commands than the ones sent for more than safety/max_sequence_errors cycles "
             "(frames delayed or lost: as for missing_frames)";
    case fault::kPotRange:
      return "a potentiometer reads outside its calibrated range (a broken wire reads 0 or 4095)";
    case fault::kTracking:
      return "an arm lagged its reference by more than safety/tracking_error_max (arm blocked, motor or amplifier "
             "off, or a motion too fast for the motors)";
    case fault::kCommandLimit:
      return "the reference left the joint limits minus safety/limit_margin";
    case fault::kMeasuredLimit:
      return "an arm is beyond its joint limits minus safety/limit_margin (pushed, or a wrong calibration: "
             "calibrate)";
    case fault::kBoxFault:
      return "the interface box latched a fault of its own (its watchdog after late commands, an amplifier "
             "overcurrent or its e-stop button: the box's flags are in /diagnostics, can)";
    case fault::kBusOff:
      return "the CAN interface is down or bus-off (cable, termination, `ip -details link show`)";
    case fault::kEstop:
      return "an emergency stop was requested (the estop service or the monitor)";
    case fault::kHeartbeatLost:
      return "no valid heartbeat from the box within the link's heartbeat timeout (box stopped or link cut)";
    case fault::kVersion:
      return "the box speaks another protocol version than this driver (protocol.md): update one of them";
    case fault::kBoxReset:
      return "the box power-cycled and lost its state";
    case fault::kForeignCommander:
      return "another node sends Commands on this bus (only one driver may command the box: stop the other)";
    case fault::kSensorJump:
      return "an encoder or pot reading jumped farther than the rig can move in one sample (noise on the sensor "
             "lines, or the simulator was reset)";
    case fault::kSensorStuck:
      return "a potentiometer did not move while its motor's torque should have moved it (pot loose on its shaft, "
             "or the motor not driving)";
  }
  return "";
}

std::string faultAdvice(uint32_t bits)
{
  std::string s;
  for (uint32_t i = 0; i < 32; ++i)
  {
    const uint32_t b = 1U << i;
    if (!(bits & b))
      continue;
    const char* n = faultName(b);
    s += (*n ? std::string(n) : "bit" + std::to_string(i)) + ": " + (*faultMeaning(b) ? faultMeaning(b) : "?") + "; ";
  }
  return s + kClearFault;
}

uint32_t SafetyMonitor::update(const SafetyInput& in)
{
  uint32_t cause = 0;
  if (in.frame_received)
  {
    missed_ = 0;
    seq_errors_ = in.sequence_ok ? 0 : seq_errors_ + 1;
  }
  else
  {
    ++missed_;
  }
  if (missed_ > c_.max_missed_frames)
    cause |= fault::kMissingFrames;
  if (seq_errors_ > c_.max_sequence_errors)
    cause |= fault::kSequence;
  if (in.frame_received)
  {
    for (int j = 0; j < 2; ++j)
    {
      const double n = in.pot_counts[j];
      if (!(n >= c_.pot_counts[j][0] && n <= c_.pot_counts[j][1]))
        cause |= fault::kPotRange;
    }
  }
  else if (latched_ & fault::kPotRange)
  {
    cause |= causes_ & fault::kPotRange;  // no new evidence: keep the last verdict
  }
  for (int j = 0; j < 2; ++j)
  {
    const double lo = c_.lower[j] + c_.limit_margin, hi = c_.upper[j] - c_.limit_margin;
    const double clo = std::min(lo, in.allow_lo[j]), chi = std::max(hi, in.allow_hi[j]);
    if (in.tracking_active && !(in.q_d[j] >= clo && in.q_d[j] <= chi))
      cause |= fault::kCommandLimit;
    if (in.tracking_active && !(std::abs(in.q_d[j] - in.q[j]) <= c_.tracking_error_max))
      cause |= fault::kTracking;
    // arming needs the arm well inside (hysteresis of one more margin), so an arm just leaving
    // a stop is not tripped by its own noise at the band's edge
    const bool well_inside = in.q[j] >= lo + c_.limit_margin && in.q[j] <= hi - c_.limit_margin;
    const bool inside = in.q[j] >= lo && in.q[j] <= hi;
    if (!in.limits_active)
    {
      limit_armed_[j] = false;
    }
    else if (!in.tracking_active)
    {
      limit_armed_[j] = well_inside;  // motors off: the arm may drift anywhere; re-evaluated at the start
    }
    else if (well_inside)
    {
      limit_armed_[j] = true;
    }
    else if (!inside && limit_armed_[j] && in.frame_received && in.tracking_active)
    {
      cause |= fault::kMeasuredLimit;
    }
  }
  if (in.box_fault)
    cause |= fault::kBoxFault;
  if (in.bus_off)
    cause |= fault::kBusOff;
  if (in.estop_request)
    cause |= fault::kEstop;
  cause |= in.other_causes;
  causes_ = cause;
  if (cause && !latched_)
    first_ = cause & (~cause + 1);  // lowest set bit
  latched_ |= cause;
  // the measured-limit cause goes away with the latch: re-arm only once back inside the band
  if (cause & fault::kMeasuredLimit)
    limit_armed_ = { { false, false } };
  return latched_;
}

bool SafetyMonitor::reset()
{
  // one-shot events (an e-stop request, a sensor jump, a stranger's Command) are gone once
  // latched; a stuck sensor is re-judged with the motors off, i.e. not at all: reset clears it
  constexpr uint32_t kEvents =
      fault::kEstop | fault::kMeasuredLimit | fault::kSensorJump | fault::kForeignCommander | fault::kSensorStuck;
  if (causes_ & ~kEvents)
    return false;
  latched_ = 0;
  first_ = 0;
  causes_ = 0;
  return true;
}

}  // namespace skater_driver
