// The non-real-time side's conversation with the loop (loop_client.h) and the calibrate
// procedure (calibration_procedure.h), against the real RtLoop on the gated lockstep clock and
// the simulator's box (skater_sim::Box + BoxRunner over the loopback bus), no ROS: answers by id
// and the refusal texts; a script run through the store, retired by the event thread at its end
// (nothing left in use) and given back when its request never reaches the loop; advance's
// argument checks and cycle counts; a calibration recovering the box's pot errors, applied to the
// controller, saved, and a second caller refused while it runs.
#include "skater_driver/calibration_procedure.h"
#include "skater_driver/loop_client.h"

#include <gtest/gtest.h>
#include <skater_can/bus.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <cstdio>
#include <future>
#include <thread>

using namespace skater_driver;

namespace
{
struct Rig
{
  skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  ControllerParams params;
  skater_sim::BoxConfig box_config;
  std::unique_ptr<Controller> ctl;
  std::unique_ptr<skater_can::Bus> box_bus;
  std::unique_ptr<skater_sim::Box> box;
  std::unique_ptr<skater_sim::BoxRunner> runner;
  std::unique_ptr<RtLoop> loop;
  ScriptStore store;
  std::unique_ptr<LoopClient> client;
  Recorder recorder{ 200000, 600000 };
  std::thread pump;
  std::atomic<bool> pumping{ true };
  std::vector<Event> heard;
  std::mutex heard_m;

  Rig()
  {
    params.clear_fault_cycles = 20;
    params.motor.rotor_inertia = 0.0;  // the box runs the memo-ideal physics
    box_config.lockstep = true;
  }
  void build(const std::string& name, bool start = true)
  {
    PotCalibration c;
    for (auto& m : c.arm)
    {
      m.gain = 5.93 / 4095;
      m.offset = 0.2;
    }
    ctl.reset(new Controller(rig, params, c));
    skater_can::BusOptions drv, bx;
    drv.rx_ids = skater_can::driverRxIds();
    bx.rx_ids = skater_can::boxRxIds();
    box_bus = skater_can::openBus("loopback://" + name, bx);
    box.reset(new skater_sim::Box(rig, skater_sim::memoIdealConfig(rig), box_config));
    runner.reset(new skater_sim::BoxRunner(*box, *box_bus));
    LoopConfig lc;
    lc.lockstep = true;
    lc.gated = true;
    lc.sched_fifo = false;
    lc.lock_memory = false;
    lc.lockstep_timeout = 5.0;
    loop.reset(new RtLoop(*ctl, skater_can::openBus("loopback://" + name, drv), lc));
    client.reset(new LoopClient(*loop, store));
    client->start([this](const Event& e) {
      std::lock_guard<std::mutex> l(heard_m);
      heard.push_back(e);
    });
    pump = std::thread([this] {
      CycleRecord r;
      while (pumping)
      {
        while (loop->popRecord(r))
          recorder.add(r);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    runner->start();
    if (start)
      loop->start();
  }
  ~Rig()
  {
    if (client)
      client->stop();
    if (loop)
      loop->stop();
    pumping = false;
    if (pump.joinable())
      pump.join();
    if (runner)
      runner->stop();
  }
  bool heardType(Event::Type t)
  {
    std::lock_guard<std::mutex> l(heard_m);
    for (const Event& e : heard)
      if (e.type == t)
        return true;
    return false;
  }
  /// Waits (wall clock, generous) until the gated clock stands still.
  void untilIdle()
  {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!loop->idle() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
};

std::unique_ptr<ScriptInterpolator> line(double q0, double q1)
{
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  for (int k = 0; k <= 10; ++k)
  {
    s.times.push_back(0.05 * k);
    s.positions.push_back({ q0 + 0.01 * k, q1 });
  }
  return std::unique_ptr<ScriptInterpolator>(new ScriptInterpolator(s));
}
}  // namespace

TEST(LoopClient, AnswersByIdWithTheirReasons)
{
  Rig r;
  r.build("lc_answers");
  r.untilIdle();
  Request h;
  h.type = Request::kHold;
  const Reply ok = r.client->call(h);
  EXPECT_TRUE(ok.ok()) << ok.text();
  EXPECT_EQ(ok.text(), "ok");
  Request m;
  m.type = Request::kMove;
  m.target = { { 0.87, 3.0 } };  // inside the fault band, outside script/position_margin
  m.duration = 1.0;
  const Reply bad = r.client->call(m);
  EXPECT_EQ(bad.status, Reply::kRejected);
  EXPECT_EQ(bad.event.code, Event::kBadTarget);
  EXPECT_NE(bad.text().find("position_margin"), std::string::npos) << bad.text();
  m.target = { { 4.5, 3.0 } };
  m.duration = 0.2;  // ~2 rad in 0.2 s: 19 rad/s peak
  const Reply fast = r.client->call(m);
  EXPECT_EQ(fast.event.code, Event::kMoveTooFast) << fast.text();
  Request e;
  e.type = Request::kEstop;
  EXPECT_TRUE(r.client->call(e).ok());
  const Reply refused = r.client->call(h);
  EXPECT_EQ(refused.status, Reply::kRejected);
  EXPECT_EQ(refused.text(), "a fault is latched (reset first): estop. " + faultAdvice(fault::kEstop));
  EXPECT_TRUE(r.heardType(Event::kFault)) << "the listener hears the fault";
}

TEST(LoopClient, AScriptRunsFromTheStoreAndIsRetiredAtItsEnd)
{
  Rig r;
  r.build("lc_script");
  r.untilIdle();
  uint32_t id = 0;
  EXPECT_EQ(r.client->runScript(0.0, id).status, Reply::kNoScript);
  Request h;
  h.type = Request::kHold;
  ASSERT_TRUE(r.client->call(h).ok());
  r.untilIdle();
  CycleRecord now;
  ASSERT_TRUE(r.loop->stoppedRecord(now));
  const uint32_t loaded = r.store.load(line(now.q_d[0], now.q_d[1]));
  const Reply run = r.client->runScript(0.0, id);
  ASSERT_TRUE(run.ok()) << run.text();
  EXPECT_EQ(id, loaded);
  r.untilIdle();  // the clock runs to the script's end
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (r.store.inUse() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(r.store.inUse(), 0u) << "retired by the event thread";
  EXPECT_TRUE(r.heardType(Event::kScriptDone));
  EXPECT_FALSE(r.store.loaded());
  // a script that does not start where the reference is: refused, and retired all the same
  r.store.load(line(now.q_d[0] + 0.5, now.q_d[1]));
  const Reply far = r.client->runScript(0.0, id);
  EXPECT_EQ(far.event.code, Event::kStartMismatch) << far.text();
  const auto end2 = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (r.store.inUse() && std::chrono::steady_clock::now() < end2)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(r.store.inUse(), 0u);
}

TEST(LoopClient, ARequestThatNeverReachesTheLoopGivesTheScriptBack)
{
  Rig r;
  r.build("lc_full", false);  // the loop does not run: its request queue fills up
  Request h;
  h.type = Request::kHold;
  while (r.client->submit(h))
  {
  }
  r.store.load(line(2.5, 3.5));
  uint32_t id = 0;
  const Reply rep = r.client->runScript(0.0, id);
  EXPECT_EQ(rep.status, Reply::kQueueFull);
  EXPECT_EQ(rep.text(), "request queue full");
  EXPECT_EQ(r.store.inUse(), 0u);
  EXPECT_TRUE(r.store.loaded()) << "loaded again, to be run later";
}

TEST(LoopClient, AdvanceChecksItsArgumentsAndRunsTheCycles)
{
  Rig r;
  r.build("lc_advance");
  r.untilIdle();
  const double T = r.loop->config().period;
  AdvanceRequest a;
  a.seconds = -1.0;
  EXPECT_NE(checkAdvance(a, T).find("seconds = -1"), std::string::npos);
  a.seconds = 1.0;
  a.still_velocity = 0.01;
  a.check_period = T / 2;
  EXPECT_NE(checkAdvance(a, T).find("check_period"), std::string::npos) << checkAdvance(a, T);
  a.check_period = 0.05;
  a.still_time = std::nan("");
  EXPECT_NE(checkAdvance(a, T).find("still_time"), std::string::npos);
  a.still_time = 0.1;
  EXPECT_EQ(checkAdvance(a, T), "");
  EXPECT_FALSE(r.client->advance(AdvanceRequest{ std::nan(""), 0, 0, 0 }, r.recorder).success);
  CycleRecord before;
  ASSERT_TRUE(r.loop->stoppedRecord(before));
  const AdvanceResult res = r.client->advance(AdvanceRequest{ 0.1, 0, 0, 0 }, r.recorder);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.cycle, before.cycle + 250);
  EXPECT_DOUBLE_EQ(res.start_time, before.time);
  CycleRecord latest;
  ASSERT_TRUE(r.recorder.latest(latest));
  EXPECT_GE(latest.cycle, res.cycle) << "the recorder has the cycles before the answer";
  // until still: the box at rest is still at once, after still_time of steps (3 steps of 0.05 s)
  const AdvanceResult st = r.client->advance(AdvanceRequest{ 10.0, 1e9, 0.05, 0.12 }, r.recorder);
  ASSERT_TRUE(st.success) << st.message;
  EXPECT_TRUE(st.still);
  EXPECT_EQ(st.cycle, res.cycle + 3 * 125);
}

TEST(CalibrationProcedure, RecoversThePotErrorsAppliesAndSaves)
{
  Rig r;
  // the box's pots differ from the nominal map (as in Controller.CalibrationRecoversPotGainAndOffset)
  r.box_config.pots[0].zero_angle = 0.25;
  r.box_config.pots[1].zero_angle = 0.16;
  r.box_config.pots[0].range = 5.93 * 0.985;
  r.box_config.pots[1].range = 5.93 * 1.01;
  r.build("lc_calibrate");  // the default calibration parameters
  r.untilIdle();
  PotCalibration nominal;
  nominal.arm = r.ctl->potMaps();
  CalibrationProcedure proc(*r.client, *r.ctl, nominal, r.params.calibration.timeout);
  const std::string file = "/tmp/skater_test_calibration_" + std::to_string(::getpid()) + ".yaml";
  std::remove(file.c_str());
  {
    std::lock_guard<std::mutex> l(r.heard_m);
    r.heard.clear();
  }
  auto first = std::async(std::launch::async, [&] { return proc.run(file, "test"); });
  // a second caller while the first runs (the loop calibrates for ~35 s of simulated time): once
  // the loop has accepted the first
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!r.heardType(Event::kAccepted) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const CalibrationOutcome second = proc.run("", "second");
  EXPECT_FALSE(second.success);
  EXPECT_NE(second.message.find("another calibration is running"), std::string::npos) << second.message;
  const CalibrationOutcome out = first.get();
  ASSERT_TRUE(out.success) << out.message;
  EXPECT_TRUE(out.applied);
  EXPECT_EQ(out.saved_to, file);
  for (int a = 0; a < 2; ++a)
  {
    const auto& p = r.box_config.pots[a];
    const double true_gain = p.range / ((1 << p.adc_bits) - 1) / (1.0 + p.gain_error);
    const double true_offset = p.zero_angle - p.offset_error * true_gain;
    EXPECT_NEAR(out.cal.arm[a].gain / true_gain, 1.0, 2e-3) << "arm " << a;
    EXPECT_NEAR(out.cal.arm[a].offset, true_offset, 5e-3) << "arm " << a;
    EXPECT_EQ(r.ctl->potMaps()[a].gain, out.cal.arm[a].gain) << "applied to the controller";
    EXPECT_EQ(proc.current().arm[a].gain, out.cal.arm[a].gain) << "in force";
  }
  EXPECT_TRUE(r.ctl->calibrated());
  const PotCalibration back = PotCalibration::loadYaml(file);
  EXPECT_NEAR(back.arm[1].offset, out.cal.arm[1].offset, 1e-9);
  std::remove(file.c_str());
  // a fault makes the next one refused by the loop, with its reason
  Request e;
  e.type = Request::kEstop;
  ASSERT_TRUE(r.client->call(e).ok());
  const CalibrationOutcome refused = proc.run("", "x");
  EXPECT_FALSE(refused.success);
  EXPECT_FALSE(refused.applied);
  EXPECT_EQ(refused.message,
            "calibration refused: a fault is latched (reset first): estop. " + faultAdvice(fault::kEstop));
}
