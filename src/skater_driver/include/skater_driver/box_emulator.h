// A minimal interface-box emulation for the driver's own unit tests and its jitter benchmark:
// answers a CommandFrame with a SensorFrame after integrating the pinned rig (RigDynamics, the
// same Lagrangian model) for one period under DC-motor torques, with potentiometer gain/offset
// errors, 12-bit quantisation, a quantised encoder, hard stops, the e-stop/fault latch and
// injectable faults. It is NOT the simulator (skater_sim models friction, stiction, tether,
// tilt, noise and the full box); it exists so that the core can be tested without it.
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/rig_model.h"

#include <skater_can/bus.h>
#include <skater_can/protocol.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

namespace skater_driver
{
struct BoxEmulatorParams
{
  MotorParams motor;
  std::array<double, 2> pot_zero{ { 0.2, 0.2 } };      ///< angle at count 0 [rad]
  std::array<double, 2> pot_range{ { 5.93, 5.93 } };   ///< angle span of counts 0..4095 [rad]
  int encoder_counts_per_rev = 2000;
  double period = 4e-4;
  int substeps = 8;
  double arm_damping = 2e-4;  ///< viscous [N m s/rad] at each arm joint
};

class BoxEmulator
{
public:
  BoxEmulator(const RigModel& m, const BoxEmulatorParams& p);

  /// Apply `c` for one period and answer with the sampled sensors.
  skater_can::SensorFrame answer(const skater_can::CommandFrame& c);

  /// True pot map of arm j: counts -> rad (what a perfect calibration recovers).
  double trueGain(int j) const { return p_.pot_range[j] / skater_can::kAdcMax; }
  double trueOffset(int j) const { return p_.pot_zero[j]; }

  Vec3 q{ 2.5, 3.5, 0.0 };  ///< (psi1, psi2, psi3) [rad]
  Vec3 qd{ 0.0, 0.0, 0.0 };
  std::array<bool, 2> pot_disconnected{ { false, false } };  ///< reads 0
  bool inject_fault = false;  ///< latch a box fault (e.g. overcurrent)
  bool estop_latched = false;
  bool fault_latched = false;
  bool motors_on = false;
  std::array<double, 2> tau{ { 0, 0 } };  ///< last applied motor torques [N m]

private:
  RigModel m_;
  RigDynamics dyn_;
  BoxEmulatorParams p_;
};

/// BoxEmulator behind a Bus in its own thread: answers every valid command frame with a sensor
/// frame at once (tests, benchmark). Not real-time; not the simulator.
class BoxServer
{
public:
  BoxServer(const RigModel& m, const BoxEmulatorParams& p, std::unique_ptr<skater_can::Bus> bus);
  ~BoxServer();
  /// @param fifo_priority > 0: run the server thread SCHED_FIFO at this priority (if allowed).
  void start(int fifo_priority = 0);
  void stop();
  uint64_t commands() const { return commands_.load(); }
  /// Stop answering (the driver sees missing frames) while true.
  std::atomic<bool> mute{ false };
  /// Run `f` on the emulator under the server's lock (fault injection from a test).
  template <typename F>
  void with(F f)
  {
    std::lock_guard<std::mutex> l(m_);
    f(box_);
  }

private:
  void run();
  BoxEmulator box_;
  std::unique_ptr<skater_can::Bus> bus_;
  std::mutex m_;
  std::atomic<bool> stop_{ false };
  std::atomic<uint64_t> commands_{ 0 };
  uint8_t heartbeat_counter_ = 0;
  std::thread thread_;
};

}  // namespace skater_driver
