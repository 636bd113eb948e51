// Test fixture: the Controller closed around the simulator's box (skater_sim::Box: the code the
// sim node runs, its protocol rules, physics and sensors), cycle by cycle and without threads,
// with the same one-cycle latency as the real loop (the answer to command k is input to cycle
// k+1). The box runs the memo-ideal physics (no free-joint friction, no rotor) with noise-free
// pots on the nominal map unless a test changes `box_config` before build().
#pragma once

#include "skater_driver/controller.h"

#include <gtest/gtest.h>
#include <skater_can/codec.h>
#include <skater_description/planar_model.h>
#include <skater_sim/box.h>

#include <memory>

namespace skater_driver
{
/// The simulated box with the arms' state in the driver's order: q = (psi1, psi2, psi3).
/// A test may write q/qd (a push, a knock) and the fault switches between cycles; the fixture
/// hands them to the box before its next cycle.
struct SimBox
{
  SimBox(const skater_description::Rig& rig, const skater_sim::BoxConfig& cfg)
    : box(rig, skater_sim::memoIdealConfig(rig), cfg)
  {
    box.physics().reset(toSim(q), toSim(qd));
    pull();
  }
  skater_sim::Box box;
  Vec3 q{ 2.5, 3.5, 0.0 };  ///< (psi1, psi2, psi3) [rad]
  Vec3 qd{ 0.0, 0.0, 0.0 };
  std::array<bool, 2> pot_disconnected{ { false, false } };  ///< reads 0 (a wire break)
  bool inject_fault = false;  ///< the amplifiers report their current limit (a latched box fault)

  /// True pot map of arm j: counts -> rad (what a perfect calibration recovers).
  double trueGain(int j) const
  {
    const auto& p = box.config().pots[j];
    return p.range / ((1 << p.adc_bits) - 1) / (1.0 + p.gain_error);
  }
  double trueOffset(int j) const
  {
    const auto& p = box.config().pots[j];
    return p.zero_angle - p.offset_error * trueGain(j);
  }
  bool estopLatched() const
  {
    return (box.faultFlags() & (skater_can::fault::kEstopCommand | skater_can::fault::kEstopButton)) != 0;
  }
  bool motorsOn() const
  {
    return box.motorsOn();
  }
  /// Last applied motor torques [N m].
  double tau(int j) const
  {
    return box.physics().motorTorque(j);
  }

  /// One command frame in; the sensor answer (false: none).
  bool answer(const skater_can::CommandFrame& c, skater_can::SensorFrame& s)
  {
    push();
    skater_sim::Outbox out;
    box.handleFrame(skater_can::encode(c), out);
    pull();
    bool got = false;
    for (int i = 0; i < out.count; ++i)
      if (skater_can::kindOf(out.frames[i]) == skater_can::MessageKind::kSensor)
        got = skater_can::decode(out.frames[i], s).ok();
    return got;
  }

private:
  static Vec3 toSim(const Vec3& v)
  {
    return Vec3(v(2), v(0), v(1));
  }
  void push()
  {
    if (q != q_seen_ || qd != qd_seen_)
      box.physics().reset(toSim(q), toSim(qd));
    skater_sim::FaultSettings f = box.faults();
    for (int j = 0; j < 2; ++j)
    {
      f.pot[j] = pot_disconnected[j] ? skater_sim::PotFault::kDisconnected : skater_sim::PotFault::kNone;
      f.overcurrent[j] = inject_fault;
    }
    box.setFaults(f);
  }
  void pull()
  {
    const Vec3& s = box.physics().state().q;
    const Vec3 v = box.physics().velocity();
    q = q_seen_ = Vec3(s(1), s(2), s(0));
    qd = qd_seen_ = Vec3(v(1), v(2), v(0));
  }
  Vec3 q_seen_, qd_seen_;
};

struct ClosedLoop
{
  skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  ControllerParams params;
  skater_sim::BoxConfig box_config;  ///< noise-free pots on the nominal map (0.2 rad, 5.93 rad)
  std::unique_ptr<SimBox> box;
  std::unique_ptr<Controller> ctl;
  skater_can::CommandFrame cmd;
  skater_can::SensorFrame last;
  CycleRecord rec;
  bool have = false;
  double t = 0.0;
  std::vector<Event> events;
  // fault injection on the link
  bool drop = false;
  int seq_offset = 0;
  bool bus_off = false;
  skater_can::EncoderUnwrapper encoder;
  uint8_t seq = 0;  ///< the next command's sequence number

  ClosedLoop()
  {
    params.clear_fault_cycles = 20;
    params.motor.rotor_inertia = 0.0;  // the box runs the memo-ideal physics
  }
  /// Limits of arm j (URDF).
  const JointLimits& limit(int j) const
  {
    return ctl->dynamics().limit(j);
  }

  /// Build with the nominal pot map = the box's nominal (or `cal` if given).
  void build(const PotCalibration* cal = nullptr)
  {
    box.reset(new SimBox(rig, box_config));
    PotCalibration c;
    for (int j = 0; j < 2; ++j)
    {
      c.arm[j].gain = 5.93 / skater_can::kAdcMax;
      c.arm[j].offset = 0.2;
    }
    ctl.reset(new Controller(rig, params, cal ? *cal : c));
  }

  void cycle()
  {
    CycleInput in;
    in.time = t;
    in.dt = params.period;
    // a sensor answering another command (seq_offset) is stale: RtLoop's DriverLink discards it
    in.have_sensor = have && seq_offset == 0;
    in.stale_sensor = have && seq_offset != 0;
    in.sensor = last;
    if (in.have_sensor)
      in.encoder_count = encoder.update(last.encoder);
    in.bus_off = bus_off;
    in.box_fault = last.fault_latched || last.estop_active;
    ctl->step(in, cmd, rec);
    Event e;
    while (ctl->popEvent(e))
      events.push_back(e);
    cmd.seq = seq;  // numbered as skater_can::DriverLink does on the real link
    seq = skater_can::seqNext(seq);
    skater_can::SensorFrame s;
    const bool got = box->answer(cmd, s);
    if (got)
      last = s;
    have = got && !drop;
    t += params.period;
  }
  void run(double seconds)
  {
    const int n = static_cast<int>(seconds / params.period + 0.5);
    for (int i = 0; i < n; ++i)
      cycle();
  }
  uint32_t request(Request r)
  {
    static uint32_t id = 100;
    r.id = ++id;
    ctl->handle(r);
    Event e;
    while (ctl->popEvent(e))
      events.push_back(e);
    return r.id;
  }
  /// The reply to request id, or kNone.
  Event::Type reply(uint32_t id) const
  {
    for (const auto& e : events)
      if (e.id == id && (e.type == Event::kAccepted || e.type == Event::kRejected))
        return e.type;
    return Event::kNone;
  }
  /// Request a run of `script` starting `delay` s from now; the reply (accepted/rejected).
  Event::Type startScript(ScriptInterpolator* script, double delay = 0.0)
  {
    Request r;
    r.type = Request::kRunScript;
    r.script = script;
    r.start_time = t + delay;
    return reply(request(r));
  }
  bool motorsOff() const
  {
    return !cmd.enable && cmd.setpoint[0] == 0 && cmd.setpoint[1] == 0;
  }
  /// Start-up, then hold where the arms are.
  void startHolding()
  {
    build();
    run(0.05);
    Request r;
    r.type = Request::kHold;
    ASSERT_EQ(reply(request(r)), Event::kAccepted);
    run(0.05);
  }
};
}  // namespace skater_driver
