// Test fixture: the Controller closed around the minimal BoxEmulator, cycle by cycle, with the
// same one-cycle latency as the real loop (the answer to command k is input to cycle k+1).
#pragma once

#include "skater_driver/box_emulator.h"
#include "skater_driver/controller.h"

#include <gtest/gtest.h>

namespace skater_driver
{
struct ClosedLoop
{
  RigModel model = RigModel::fromUrdfFile(SKATER_URDF);
  ControllerParams params;
  BoxEmulatorParams box_params;
  std::unique_ptr<BoxEmulator> box;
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

  ClosedLoop() { params.clear_fault_cycles = 20; }

  /// Build with the nominal pot map = the emulator's nominal (or `cal` if given).
  void build(const PotCalibration* cal = nullptr)
  {
    box.reset(new BoxEmulator(model, box_params));
    PotCalibration c;
    for (int j = 0; j < 2; ++j)
    {
      c.arm[j].gain = 5.93 / skater_can::kAdcMax;
      c.arm[j].offset = 0.2;
    }
    ctl.reset(new Controller(model, params, cal ? *cal : c));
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
    if (in.have_sensor) in.encoder_count = encoder.update(last.encoder);
    in.bus_off = bus_off;
    in.box_fault = last.fault_latched || last.estop_active;  // the emulator latches only disabling faults
    ctl->step(in, cmd, rec);
    Event e;
    while (ctl->popEvent(e)) events.push_back(e);
    last = box->answer(cmd);
    have = !drop;
    t += params.period;
  }
  void run(double seconds)
  {
    const int n = static_cast<int>(seconds / params.period + 0.5);
    for (int i = 0; i < n; ++i) cycle();
  }
  uint32_t request(Request r)
  {
    static uint32_t id = 100;
    r.id = ++id;
    ctl->handle(r);
    Event e;
    while (ctl->popEvent(e)) events.push_back(e);
    return r.id;
  }
  /// The reply to request id, or kNone.
  Event::Type reply(uint32_t id) const
  {
    for (const auto& e : events)
      if (e.id == id && (e.type == Event::kAccepted || e.type == Event::kRejected)) return e.type;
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
  bool motorsOff() const { return !cmd.enable && cmd.setpoint[0] == 0 && cmd.setpoint[1] == 0; }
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
