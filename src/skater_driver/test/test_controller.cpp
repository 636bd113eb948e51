// The whole per-cycle pipeline closed around the minimal box emulation: move and hold within a
// stated error, a script followed with a stated RMS error (better with the model feed-forward),
// e-stop and each injected fault zeroing the motors in the cycle it latches, reset only once
// the cause is gone, a script with a bad start causing no motion, calibration recovering the
// potentiometers' gain and offset errors.
#include "rig_fixture.h"

#include "skater_driver/calibration.h"

#include <cmath>
#include <functional>

using namespace skater_driver;

TEST(Controller, TorqueToDacInvertsTheMotorModel)
{
  ClosedLoop L;
  L.build();
  const MotorParams& m = L.params.motor;
  for (double tau : { -0.3, -0.05, 0.0, 0.1, 0.4 })
    for (double w : { -3.0, 0.0, 2.0 })
    {
      const int16_t c = L.ctl->torqueToDac(tau, w);
      const double v = c * skater_can::kDacVoltsPerCount * m.amp_gain;
      const double tau_back = m.torque_constant * (v - m.back_emf * w) / m.resistance;
      EXPECT_NEAR(tau_back, tau, m.torque_constant / m.resistance * skater_can::kDacVoltsPerCount * m.amp_gain);
    }
  // 24 V supply through a 3 V/V amplifier: at most 8 V of the 10 V DAC range
  EXPECT_EQ(L.ctl->torqueToDac(100.0, 0.0), static_cast<int16_t>(std::round(8.0 / skater_can::kDacVoltsPerCount)));
  EXPECT_LE(L.ctl->torqueToDac(1e9, 0.0), skater_can::kSetpointMax);
  EXPECT_GE(L.ctl->torqueToDac(-1e9, 0.0), skater_can::kSetpointMin);
  EXPECT_EQ(L.ctl->torqueToDac(std::nan(""), 0.0), 0);
}

TEST(Controller, IdleUntilCommandedThenMovesAndHolds)
{
  ClosedLoop L;
  L.build();
  L.run(0.1);
  EXPECT_EQ(L.ctl->mode(), Mode::kIdle);
  EXPECT_TRUE(L.motorsOff());
  Request r;
  r.type = Request::kMove;
  r.target = { { 3.0, 2.4 } };
  r.duration = 1.0;
  ASSERT_EQ(L.reply(L.request(r)), Event::kAccepted) << faultNames(L.ctl->faults());
  double max_e = 0;
  for (int i = 0; i < 2500; ++i)
  {
    L.cycle();
    max_e = std::max({ max_e, std::abs(L.rec.e[0]), std::abs(L.rec.e[1]) });
  }
  L.run(0.5);
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
  // stated: tracking error during a 1 s move < 0.01 rad; hold error <= the quiet hold's wake band
  EXPECT_LT(max_e, 0.01);
  EXPECT_NEAR(L.box->q(0), 3.0, L.params.hold.wake_band);
  EXPECT_NEAR(L.box->q(1), 2.4, L.params.hold.wake_band);
  EXPECT_EQ(L.ctl->faults(), 0u);
}

TEST(Controller, QuietHoldLetsASettledArmGoAndWakesWhenPushed)
{
  ClosedLoop L;
  L.startHolding();
  const std::array<double, 2> ref{ { L.rec.q_d[0], L.rec.q_d[1] } };
  // settled: both arms quiet after the settle time, still "hold" (tracking, faults armed)
  L.run(0.3);
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
  EXPECT_TRUE(L.ctl->quiet(0));
  EXPECT_TRUE(L.ctl->quiet(1));
  EXPECT_TRUE(L.cmd.enable);
  // only the damping on the slow velocity estimate: torques under 1 mN m
  double tau_q = 0.0;
  for (int i = 0; i < 2500; ++i)
  {
    L.cycle();
    tau_q = std::max({ tau_q, std::abs(L.rec.tau[0]), std::abs(L.rec.tau[1]) });
    ASSERT_TRUE(L.ctl->quiet(0) && L.ctl->quiet(1)) << "woke at cycle " << i;
  }
  EXPECT_LT(tau_q, 1e-3);
  // pushed 20 mrad (> wake_band): arm 0 wakes, is driven back inside the quiet band and let go
  // again (arm 1 may wake too: the return reacts on it through the free body)
  bool woke = false;
  for (int i = 0; i < 2500; ++i)
  {
    if (i < 40)
      L.box->q(0) += 0.0005;  // 1.25 rad/s for 16 ms: a push, not a teleport (a sensor jump)
    L.cycle();
    woke = woke || !L.ctl->quiet(0);
  }
  EXPECT_TRUE(woke);
  EXPECT_TRUE(L.ctl->quiet(0));
  EXPECT_TRUE(L.ctl->quiet(1));
  EXPECT_NEAR(L.box->q(0), ref[0], L.params.hold.wake_band);
  EXPECT_NEAR(L.box->q(1), ref[1], L.params.hold.wake_band);
  // a move wakes both at once
  Request m;
  m.type = Request::kMove;
  m.target = { { ref[0] + 0.2, ref[1] } };
  m.duration = 0.5;
  ASSERT_EQ(L.reply(L.request(m)), Event::kAccepted);
  L.cycle();
  EXPECT_FALSE(L.ctl->quiet(0));
  EXPECT_FALSE(L.ctl->quiet(1));
  EXPECT_NE(L.cmd.setpoint[0], 0);
}

TEST(Controller, QuietHoldOffKeepsTheLawOn)
{
  ClosedLoop L;
  L.params.hold.quiet_band = 0.0;
  L.startHolding();
  const double ref = L.rec.q_d[0];
  L.box->q(0) += 0.006;  // an error the law works on
  bool ff = false;
  for (int i = 0; i < 1250; ++i)
  {
    L.cycle();
    ASSERT_FALSE(L.ctl->quiet(0) || L.ctl->quiet(1) || L.rec.quiet[0] || L.rec.quiet[1]);
    ff = ff || L.rec.tau_eq[0] != 0.0;
  }
  EXPECT_TRUE(ff) << "the law's feed-forward never acted";
  EXPECT_NEAR(L.box->q(0), ref, 2e-3);  // the law's own hold precision
}

TEST(Controller, FaultWhileQuietZeroesTheMotorsAndEndsTheQuietHold)
{
  ClosedLoop L;
  L.startHolding();
  L.run(0.3);
  ASSERT_TRUE(L.ctl->quiet(0) && L.ctl->quiet(1));
  EXPECT_TRUE(L.rec.quiet[0] && L.rec.quiet[1]);
  Request e;
  e.type = Request::kEstop;
  L.request(e);
  L.cycle();
  EXPECT_TRUE(L.motorsOff());
  EXPECT_FALSE(L.ctl->quiet(0) || L.ctl->quiet(1));
  EXPECT_FALSE(L.rec.quiet[0] || L.rec.quiet[1]);
}

TEST(Controller, MoveOutsideLimitsRejectedNoMotion)
{
  ClosedLoop L;
  L.startHolding();
  const Vec3 q0 = L.box->q;
  Request r;
  r.type = Request::kMove;
  r.target = { { 5.369, 2.4 } };
  r.duration = 1.0;
  EXPECT_EQ(L.reply(L.request(r)), Event::kRejected);
  L.run(0.5);
  EXPECT_NEAR(L.box->q(0), q0(0), 2e-3);
  EXPECT_NEAR(L.box->q(1), q0(1), 2e-3);
}

TEST(Controller, MoveFeasibilityIsCheckMoves)
{
  // one rule for the node and the controller (move.h): the target inside the scripts' band
  // (script/position_margin, wider than the fault band's safety/limit_margin) and the minimum-jerk
  // profile's peaks within script/max_velocity and max_acceleration; nothing moves when refused
  ClosedLoop L;
  L.startHolding();
  ASSERT_GT(L.params.script.position_margin, L.params.safety.limit_margin);
  const double between = L.limit(0).lower + 0.5 * (L.params.script.position_margin + L.params.safety.limit_margin);
  const auto code = [&](const Request& r) {
    const uint32_t id = L.request(r);
    for (const auto& e : L.events)
      if (e.id == id && (e.type == Event::kAccepted || e.type == Event::kRejected))
        return e.code;
    return Event::kOk;
  };
  const Vec3 q0 = L.box->q;
  Request m;
  m.type = Request::kMove;
  m.target = { { between, L.rec.q_d[1] } };
  m.duration = 2.0;
  EXPECT_EQ(code(m), Event::kBadTarget) << "inside the fault band, outside the scripts' band";
  // 1 rad: the shortest duration is the larger of 15/8 d / v_max and sqrt(10/sqrt3 d / a_max)
  const ScriptLimits& S = L.params.script;
  const double T_min = std::max(MinJerk::kPeakVelocity * 1.0 / S.max_velocity,
                                std::sqrt(MinJerk::peakAcceleration() * 1.0 / S.max_acceleration));
  m.target = { { L.rec.q_d[0] + 1.0, L.rec.q_d[1] } };
  m.duration = 0.99 * T_min;
  EXPECT_EQ(code(m), Event::kMoveTooFast);
  L.run(0.2);
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
  EXPECT_NEAR(L.box->q(0), q0(0), 2e-3);
  m.duration = 1.01 * T_min;
  EXPECT_EQ(code(m), Event::kOk);
  EXPECT_EQ(L.ctl->mode(), Mode::kMove);
}

TEST(Controller, CalibrateWhileCalibratingIsRefused)
{
  ClosedLoop L;
  L.startHolding();
  Request c;
  c.type = Request::kCalibrate;
  ASSERT_EQ(L.reply(L.request(c)), Event::kAccepted);
  L.run(0.2);
  const uint32_t again = L.request(c);
  EXPECT_EQ(L.reply(again), Event::kRejected) << "the readings of the first must not be restarted";
  EXPECT_EQ(L.ctl->mode(), Mode::kCalibrate);
}

namespace
{
Script sine(double a1, double a2, double c1, double c2, double T, double f)
{
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  const double w = 2 * M_PI * f;
  for (double t = 0; t <= T + 1e-9; t += 0.01)
  {
    s.times.push_back(t);
    // u = (a sin, a cos) loops (memo sec. 3.3), starting at rest by a smooth envelope
    const double env = t < 0.5 ? std::pow(std::sin(M_PI * t), 2) : 1.0;  // 0 -> 1 over 0.5 s, C1
    const double denv = t < 0.5 ? M_PI * std::sin(2 * M_PI * t) : 0.0;
    const double ddenv = t < 0.5 ? 2 * M_PI * M_PI * std::cos(2 * M_PI * t) : 0.0;
    const double s1 = std::sin(w * t), c1w = std::cos(w * t);
    s.positions.push_back({ c1 + a1 * env * s1, c2 + a2 * env * (c1w - 1) });
    s.velocities.push_back({ a1 * (denv * s1 + env * w * c1w), a2 * (denv * (c1w - 1) - env * w * s1) });
    s.accelerations.push_back({ a1 * (ddenv * s1 + 2 * denv * w * c1w - env * w * w * s1),
                                a2 * (ddenv * (c1w - 1) - 2 * denv * w * s1 - env * w * w * c1w) });
  }
  return s;
}

double runScriptRms(bool feed_forward)
{
  ClosedLoop L;
  L.params.feed_forward = feed_forward;
  L.startHolding();
  const Script s = sine(0.6, 0.6, L.rec.q_d[0], L.rec.q_d[1], 4.0, 1.0);
  ScriptInterpolator interp(s);
  EXPECT_EQ(L.startScript(&interp, 0.01), Event::kAccepted);
  double se = 0;
  int n = 0;
  for (int i = 0; i < 11000; ++i)
  {
    L.cycle();
    if (L.rec.script_time >= 0)
    {
      se += L.rec.e[0] * L.rec.e[0] + L.rec.e[1] * L.rec.e[1];
      n += 2;
    }
  }
  bool done = false, retired = false;
  for (const auto& e : L.events)
  {
    done = done || e.type == Event::kScriptDone;
    retired = retired || (e.type == Event::kRetired && e.script == &interp);
  }
  EXPECT_TRUE(done);
  EXPECT_TRUE(retired);
  EXPECT_EQ(L.ctl->faults(), 0u);
  EXPECT_GT(n, 9000);
  return std::sqrt(se / n);
}
}  // namespace

TEST(Controller, FollowsScriptWithStatedRmsAndFeedForwardHelps)
{
  const double with_ff = runScriptRms(true);
  const double without = runScriptRms(false);
  std::printf("script RMS tracking error: %.3g rad with feed-forward, %.3g rad without\n", with_ff, without);
  EXPECT_LT(with_ff, 8e-3);  // stated (doc/control.md): RMS < 8 mrad on 1 Hz, 0.6 rad loops, default gains
  EXPECT_LT(with_ff, without);
}

TEST(Controller, ApplyingACalibrationStopsAndHandsBackARunningScript)
{
  ClosedLoop L;
  L.startHolding();
  const Script s = sine(0.3, 0.3, L.rec.q_d[0], L.rec.q_d[1], 3.0, 1.0);
  ScriptInterpolator interp(s);
  ASSERT_EQ(L.startScript(&interp), Event::kAccepted);
  L.run(0.5);
  ASSERT_EQ(L.ctl->mode(), Mode::kScript);
  Request ap;
  ap.type = Request::kApplyCalibration;
  for (int a = 0; a < 2; ++a)
  {
    ap.maps[a].gain = 5.93 / skater_can::kAdcMax;
    ap.maps[a].offset = 0.2;
  }
  ASSERT_EQ(L.reply(L.request(ap)), Event::kAccepted);
  bool retired = false;
  for (const auto& e : L.events)
    retired = retired || (e.type == Event::kRetired && e.script == &interp);
  EXPECT_TRUE(retired) << "the script must be handed back";
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
  L.run(0.5);
  EXPECT_EQ(L.ctl->faults(), 0u) << faultNames(L.ctl->faults());
}

TEST(Controller, CommandsDuringAScriptAreRefusedAndAbortRetiresIt)
{
  // the rule (doc/driver.md): move, hold, calibrate and another run are refused while a script
  // runs; abort (and disable, e-stop) pre-empt it explicitly and hand it back
  ClosedLoop L;
  L.startHolding();
  const Script s = sine(0.3, 0.3, L.rec.q_d[0], L.rec.q_d[1], 3.0, 1.0);
  ScriptInterpolator interp(s), other(s);
  ASSERT_EQ(L.startScript(&interp), Event::kAccepted);
  L.run(0.3);
  auto code = [&](uint32_t id) {
    for (const auto& e : L.events)
      if (e.id == id && e.type == Event::kRejected)
        return e.code;
    return Event::kOk;
  };
  Request m;
  m.type = Request::kMove;
  m.target = { { 2.6, 3.4 } };
  m.duration = 1.0;
  EXPECT_EQ(code(L.request(m)), Event::kScriptRunning);
  Request h;
  h.type = Request::kHold;
  EXPECT_EQ(code(L.request(h)), Event::kScriptRunning);
  Request c;
  c.type = Request::kCalibrate;
  EXPECT_EQ(code(L.request(c)), Event::kScriptRunning);
  Request r;
  r.type = Request::kRunScript;
  r.script = &other;
  r.start_time = L.t;
  EXPECT_EQ(code(L.request(r)), Event::kScriptRunning);
  bool other_back = false;
  for (const auto& e : L.events)
    other_back = other_back || (e.type == Event::kRetired && e.script == &other);
  EXPECT_TRUE(other_back) << "a refused script is handed straight back";
  EXPECT_EQ(L.ctl->mode(), Mode::kScript) << "the running script goes on";
  L.run(0.1);
  EXPECT_GE(L.rec.script_time, 0.35);
  Request a;
  a.type = Request::kAbort;
  EXPECT_EQ(L.reply(L.request(a)), Event::kAccepted);
  bool back = false;
  for (const auto& e : L.events)
    back = back || (e.type == Event::kRetired && e.script == &interp);
  EXPECT_TRUE(back) << "abort retires the script (its progress ends)";
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
  EXPECT_EQ(L.reply(L.request(m)), Event::kAccepted) << "and commands are taken again";
}

TEST(Controller, ScriptWithBadStartRejectedNoMotion)
{
  ClosedLoop L;
  L.startHolding();
  const Vec3 q0 = L.box->q;
  const Script s = sine(0.5, 0.5, L.rec.q_d[0] + 0.3, L.rec.q_d[1], 2.0, 1.0);
  ScriptInterpolator interp(s);
  EXPECT_EQ(L.startScript(&interp), Event::kRejected);
  bool retired = false;
  for (const auto& e : L.events)
    retired = retired || (e.type == Event::kRetired && e.script == &interp);
  EXPECT_TRUE(retired);
  L.run(1.0);
  EXPECT_NEAR(L.box->q(0), q0(0), 2e-3);
  EXPECT_NEAR(L.box->q(1), q0(1), 2e-3);
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
}

TEST(Controller, EstopZeroesMotorsInTheSameCycleAndLatches)
{
  ClosedLoop L;
  L.startHolding();
  Request m;
  m.type = Request::kMove;
  m.target = { { L.rec.q_d[0] + 0.5, L.rec.q_d[1] - 0.5 } };
  m.duration = 1.0;
  L.request(m);
  L.run(0.4);
  ASSERT_TRUE(L.cmd.enable);
  ASSERT_NE(L.cmd.setpoint[0], 0);
  Request e;
  e.type = Request::kEstop;
  L.request(e);
  L.cycle();  // the very next command frame
  EXPECT_TRUE(L.motorsOff());
  EXPECT_TRUE(L.cmd.estop);
  EXPECT_EQ(L.ctl->faults(), fault::kEstop);
  L.run(0.2);
  EXPECT_TRUE(L.motorsOff());
  EXPECT_EQ(L.reply(L.request(m)), Event::kRejected);  // latched: no move
  // reset: the box's latch is cleared too, then the driver's
  Request r;
  r.type = Request::kReset;
  const uint32_t id = L.request(r);
  L.run(0.1);
  EXPECT_EQ(L.reply(id), Event::kAccepted);
  EXPECT_EQ(L.ctl->faults(), 0u);
  EXPECT_FALSE(L.box->estopLatched());
  EXPECT_TRUE(L.motorsOff());  // idle after a reset until commanded
}

namespace
{
// Runs until the fault latches; checks the motors are off in that very cycle.
void expectLatchZeroes(ClosedLoop& L, uint32_t bit, int max_cycles)
{
  for (int i = 0; i < max_cycles; ++i)
  {
    const bool before = L.ctl->faults() & bit;
    L.cycle();
    if (!before && (L.ctl->faults() & bit))
    {
      EXPECT_TRUE(L.motorsOff()) << faultName(bit) << ": motors not zeroed in the latching cycle";
      return;
    }
    ASSERT_TRUE(L.cmd.enable) << faultName(bit) << ": motors off before the fault (" << faultNames(L.ctl->faults())
                              << ")";
  }
  FAIL() << faultName(bit) << " never latched";
}

void expectResetOnlyWhenGone(ClosedLoop& L, const std::function<void()>& remove_cause)
{
  Request r;
  r.type = Request::kReset;
  uint32_t id = L.request(r);
  L.run(0.1);
  EXPECT_EQ(L.reply(id), Event::kRejected) << "reset accepted while the cause is present";
  EXPECT_NE(L.ctl->faults(), 0u);
  remove_cause();
  L.run(0.05);
  EXPECT_NE(L.ctl->faults(), 0u) << "fault not latched after its cause went away";
  id = L.request(r);
  L.run(0.1);
  EXPECT_EQ(L.reply(id), Event::kAccepted);
  EXPECT_EQ(L.ctl->faults(), 0u);
}
}  // namespace

TEST(Controller, MissingFramesLatchAfterNAndZero)
{
  ClosedLoop L;
  L.params.safety.max_missed_frames = 5;
  L.startHolding();
  L.drop = true;
  int cycles = 0;
  while (!(L.ctl->faults() & fault::kMissingFrames) && cycles < 100)
  {
    L.cycle();
    ++cycles;
    if (L.ctl->faults())
      EXPECT_TRUE(L.motorsOff());
  }
  // the first cycle without a frame is the one after drop was set (1 cycle latency): N + 2
  EXPECT_EQ(cycles, 5 + 2);
  expectResetOnlyWhenGone(L, [&] { L.drop = false; });
}

TEST(Controller, SequenceMismatchLatches)
{
  ClosedLoop L;
  L.params.safety.max_sequence_errors = 3;
  L.startHolding();
  L.seq_offset = 7;
  expectLatchZeroes(L, fault::kSequence, 20);
  expectResetOnlyWhenGone(L, [&] { L.seq_offset = 0; });
}

TEST(Controller, PotWireBreakLatches)
{
  ClosedLoop L;
  L.startHolding();
  L.box->pot_disconnected[1] = true;
  expectLatchZeroes(L, fault::kPotRange, 5);
  expectResetOnlyWhenGone(L, [&] { L.box->pot_disconnected[1] = false; });
}

TEST(Controller, BoxFaultLatches)
{
  ClosedLoop L;
  L.startHolding();
  L.box->inject_fault = true;
  expectLatchZeroes(L, fault::kBoxFault, 5);
  expectResetOnlyWhenGone(L, [&] { L.box->inject_fault = false; });
}

TEST(Controller, BusOffLatches)
{
  ClosedLoop L;
  L.startHolding();
  L.bus_off = true;
  expectLatchZeroes(L, fault::kBusOff, 2);
  expectResetOnlyWhenGone(L, [&] { L.bus_off = false; });
}

TEST(Controller, TrackingErrorLatches)
{
  ClosedLoop L;
  L.params.safety.tracking_error_max = 0.1;
  L.startHolding();
  L.box->q(0) += 0.3;  // the arm is knocked away (e.g. a slipping coupling)
  L.box->qd(0) = 0;
  expectLatchZeroes(L, fault::kTracking, 5);
}

TEST(Controller, MeasuredAngleNearStopLatches)
{
  ClosedLoop L;
  L.params.safety.tracking_error_max = 10.0;
  L.startHolding();
  L.box->q(1) = L.limit(1).lower + 0.005;  // inside limit + margin
  expectLatchZeroes(L, fault::kMeasuredLimit, 5);
}

TEST(Controller, CalibrationRecoversPotGainAndOffset)
{
  ClosedLoop L;
  // the box's pots differ from the nominal map by +0.05 rad offset and -1.5 % range
  L.box_config.pots[0].zero_angle = 0.25;
  L.box_config.pots[1].zero_angle = 0.16;
  L.box_config.pots[0].range = 5.93 * 0.985;
  L.box_config.pots[1].range = 5.93 * 1.01;
  L.params.calibration.speed = 1.0;
  L.params.calibration.settle_cycles = 100;
  L.params.calibration.samples = 100;
  L.build();
  L.run(0.05);
  Request c;
  c.type = Request::kCalibrate;
  const uint32_t id = L.request(c);
  ASSERT_EQ(L.reply(id), Event::kAccepted);
  bool got = false;
  for (int i = 0; i < 60 * 2500 && !got; ++i)
  {
    L.cycle();
    for (const auto& e : L.events)
      got = got || (e.type == Event::kCalibrationData && e.id == id);
    ASSERT_EQ(L.ctl->faults(), 0u) << faultNames(L.ctl->faults());
  }
  ASSERT_TRUE(got) << "calibration did not finish";
  const CalibrationData& d = L.ctl->calibrationData();
  Request ap;
  ap.type = Request::kApplyCalibration;
  for (int a = 0; a < 2; ++a)
  {
    std::vector<double> lo(d.counts[a][0].begin(), d.counts[a][0].begin() + d.n[a][0]);
    std::vector<double> hi(d.counts[a][1].begin(), d.counts[a][1].begin() + d.n[a][1]);
    const PotMap m = fitPotentiometer(lo, L.limit(a).lower, hi, L.limit(a).upper);
    EXPECT_NEAR(m.gain / L.box->trueGain(a), 1.0, 2e-3) << "arm " << a;
    EXPECT_NEAR(m.offset, L.box->trueOffset(a), 5e-3) << "arm " << a;
    EXPECT_LT(m.residual, 2e-3);
    ap.maps[a] = m;
  }
  L.request(ap);
  L.run(0.2);
  for (int a = 0; a < 2; ++a)
    EXPECT_NEAR(L.rec.q[a], L.box->q(a), 3e-3);
  EXPECT_TRUE(L.ctl->calibrated());
  EXPECT_EQ(L.ctl->mode(), Mode::kHold);
}

TEST(Controller, MovesAwayFromAStopTheArmRestsAt)
{
  ClosedLoop L;
  L.build();
  L.box->q(0) = L.limit(0).lower;  // resting on the lower stop (inside limit + margin)
  L.run(0.05);
  Request r;
  r.type = Request::kMove;
  r.target = { { 2.0, L.rec.q[1] } };
  r.duration = 1.0;
  ASSERT_EQ(L.reply(L.request(r)), Event::kAccepted);
  L.run(1.5);
  EXPECT_EQ(L.ctl->faults(), 0u) << faultNames(L.ctl->faults());
  EXPECT_NEAR(L.box->q(0), 2.0, L.params.hold.wake_band);
  // a hold at the stop itself is also allowed (the reference stays where the arm is) ...
  ClosedLoop H;
  H.build();
  H.box->q(1) = H.limit(1).upper;
  H.run(0.05);
  Request h;
  h.type = Request::kHold;
  ASSERT_EQ(H.reply(H.request(h)), Event::kAccepted);
  H.run(0.5);
  EXPECT_EQ(H.ctl->faults(), 0u) << faultNames(H.ctl->faults());
}
