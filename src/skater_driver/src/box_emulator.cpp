// Minimal box emulation (box_emulator.h).
#include "skater_driver/box_emulator.h"

#include <pthread.h>
#include <sched.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include <skater_can/codec.h>

namespace skater_driver
{
BoxEmulator::BoxEmulator(const RigModel& m, const BoxEmulatorParams& p) : m_(m), dyn_(m), p_(p) {}

skater_can::SensorFrame BoxEmulator::answer(const skater_can::CommandFrame& c)
{
  if (c.estop) estop_latched = true;
  if (inject_fault) fault_latched = true;
  if (c.clear_fault && !c.enable)
  {
    estop_latched = false;
    if (!inject_fault) fault_latched = false;
  }
  motors_on = c.enable && !estop_latched && !fault_latched;
  const MotorParams& mp = p_.motor;
  const double h = p_.period / p_.substeps;
  for (int k = 0; k < p_.substeps; ++k)
  {
    Vec3 tq = Vec3::Zero();
    for (int j = 0; j < 2; ++j)
    {
      double v = motors_on ? c.setpoint[j] * skater_can::kDacVoltsPerCount * mp.amp_gain : 0.0;
      v = std::max(-mp.supply_voltage, std::min(mp.supply_voltage, v));
      tau[j] = motors_on ? mp.torque_constant * (v - mp.back_emf * qd(j)) / mp.resistance : 0.0;
      tq(j) = tau[j] - p_.arm_damping * qd(j);
    }
    const Vec3 qdd = dyn_.massMatrix(q).ldlt().solve(tq - dyn_.coriolis(q, qd));
    qd += h * qdd;  // semi-implicit Euler
    q += h * qd;
    for (int j = 0; j < 2; ++j)
    {
      // rigid hard stops: no tunnelling, inelastic
      if (q(j) < m_.limits[j].lower)
      {
        q(j) = m_.limits[j].lower;
        if (qd(j) < 0) qd(j) = 0;
      }
      if (q(j) > m_.limits[j].upper)
      {
        q(j) = m_.limits[j].upper;
        if (qd(j) > 0) qd(j) = 0;
      }
    }
  }
  skater_can::SensorFrame s;
  s.seq_echo = c.seq;
  for (int j = 0; j < 2; ++j)
  {
    const double counts = std::round((q(j) - p_.pot_zero[j]) / p_.pot_range[j] * skater_can::kAdcMax);
    s.pot[j] = pot_disconnected[j] ? 0 : static_cast<uint16_t>(std::max(0.0, std::min(double(skater_can::kAdcMax), counts)));
  }
  const int64_t enc = static_cast<int64_t>(std::floor(q(2) / (2 * M_PI) * p_.encoder_counts_per_rev));
  s.encoder = static_cast<uint16_t>(enc & 0xFFFF);
  s.motors_enabled = motors_on;
  s.fault_latched = fault_latched || estop_latched;
  s.estop_active = estop_latched;
  return s;
}

BoxServer::BoxServer(const RigModel& m, const BoxEmulatorParams& p, std::unique_ptr<skater_can::Bus> bus)
  : box_(m, p), bus_(std::move(bus))
{
}

BoxServer::~BoxServer() { stop(); }

void BoxServer::start(int fifo_priority)
{
  stop_ = false;
  thread_ = std::thread(&BoxServer::run, this);
  if (fifo_priority > 0)
  {
    sched_param sp{};
    sp.sched_priority = fifo_priority;
    pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);  // best effort
  }
}

void BoxServer::stop()
{
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void BoxServer::run()
{
  using namespace skater_can;
  Frame f;
  while (!stop_)
  {
    const ReceiveResult r = bus_->receive(f, std::chrono::milliseconds(20));
    if (r.status != ReceiveStatus::kFrame || kindOf(f) != MessageKind::kCommand) continue;
    CommandFrame c;
    if (!decode(f, c).ok()) continue;
    commands_.fetch_add(1);
    SensorFrame s;
    {
      std::lock_guard<std::mutex> l(m_);
      s = box_.answer(c);
    }
    if (mute) continue;
    Frame out;
    if (encode(s, out).ok()) bus_->send(out);
    // the protocol's heartbeat, one per 250 commands (100 ms at 2500 Hz), the first at once
    if ((commands_.load() - 1) % (kHeartbeatPeriodMs * 1000 / kCommandPeriodUs) == 0)
    {
      Heartbeat h;
      h.counter = heartbeat_counter_++;
      h.state = s.motors_enabled ? BoxState::kEnabled : (s.fault_latched ? BoxState::kFault : BoxState::kDisabled);
      if (encode(h, out).ok()) bus_->send(out);
    }
  }
}

}  // namespace skater_driver
