// Benchmark (prints figures; not a test): physics steps per second and real-time factor, and
// lockstep cycles per second through each transport with a minimal client that sends a
// command and waits for its sensor frame, 150 000 cycles (a 60 s experiment) per transport.
//   sim_bench URDF [cycles] [transport ...]   (default transports: loopback, udp)
#include "skater_sim/box.h"
#include "skater_sim/box_runner.h"

#include <skater_can/bus.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace sc = skater_can;
using Clock = std::chrono::steady_clock;

namespace
{
double seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

void physicsBench(const skater_description::Rig& rig, const std::string& mode, int cycles)
{
  skater_sim::PhysicsConfig cfg = skater_sim::configForMode(mode, rig);
  skater_sim::Physics sim(rig, cfg);
  sim.setMotorsEnabled(true);
  const auto t0 = Clock::now();
  for (int c = 0; c < cycles; ++c)
  {
    const int s = int(800 * std::sin(c * 0.0025));
    sim.setDacCounts(0, s);
    sim.setDacCounts(1, -s);
    sim.stepCycle();
  }
  const double dt = seconds(t0, Clock::now());
  std::printf("physics %-10s: %9.0f steps/s  %8.0f cycles/s  real-time factor %6.1f  (%d substeps, order %d)\n",
              mode.c_str(), cycles * cfg.substeps / dt, cycles / dt, cycles * cfg.cycle / dt, cfg.substeps, cfg.order);
}

void lockstepBench(const skater_description::Rig& rig, const std::string& box_spec, const std::string& drv_spec,
                   int cycles)
{
  std::unique_ptr<sc::Bus> box_bus, drv_bus;
  try
  {
    sc::BusOptions bo;
    bo.rx_ids = sc::boxRxIds();
    box_bus = sc::openBus(box_spec, bo);
    sc::BusOptions dopt;
    dopt.rx_ids = sc::driverRxIds();
    drv_bus = sc::openBus(drv_spec, dopt);
  }
  catch (const std::exception& e)
  {
    std::printf("lockstep %-40s: skipped (%s)\n", box_spec.c_str(), e.what());
    return;
  }
  skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
  bc.lockstep = true;
  skater_sim::Box box(rig, skater_sim::rigConfig(rig), bc);
  skater_sim::BoxRunner runner(box, *box_bus, 250);
  runner.start();
  sc::Frame in;
  uint64_t lost = 0;
  const auto t0 = Clock::now();
  for (int c = 0; c < cycles; ++c)
  {
    sc::CommandFrame cmd;
    cmd.seq = static_cast<uint8_t>(c);
    cmd.enable = c > 0;  // the first Command acknowledges the box's power-up (protocol 2)
    cmd.clear_fault = c == 0;
    cmd.setpoint = { { int16_t(600 * std::sin(c * 0.0025)), int16_t(600 * std::cos(c * 0.0025)) } };
    drv_bus->send(sc::encode(cmd));
    for (;;)
    {
      const auto r = drv_bus->receive(in, std::chrono::milliseconds(200));
      if (!r.ok())
      {
        ++lost;
        break;
      }
      if (sc::kindOf(in) == sc::MessageKind::kSensor)
        break;
    }
  }
  const double dt = seconds(t0, Clock::now());
  runner.stop();
  std::printf("lockstep %-40s: %8.0f cycles/s  %d cycles in %.2f s  (%.1f us/cycle, %llu lost, sim t = %.1f s)\n",
              box_spec.c_str(), cycles / dt, cycles, dt, 1e6 * dt / cycles, (unsigned long long)lost,
              box.physics().state().time);
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s URDF [cycles] [transport ...]\n", argv[0]);
    return 2;
  }
  const auto rig = skater_description::loadRig(argv[1]);
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 150000;
  std::vector<std::string> transports;
  for (int i = 3; i < argc; ++i)
    transports.push_back(argv[i]);
  if (transports.empty())
    transports = { "loopback", "udp" };
  physicsBench(rig, "memo-ideal", cycles);
  physicsBench(rig, "rig", cycles);
  for (const auto& t : transports)
  {
    if (t == "loopback")
      lockstepBench(rig, "loopback://bench", "loopback://bench", cycles);
    else if (t == "udp")
      lockstepBench(rig, "udp://127.0.0.1:21000?local=21001", "udp://127.0.0.1:21001?local=21000", cycles);
    else
      lockstepBench(rig, t, t, cycles);  // e.g. vcan0: both ends on one interface
  }
  return 0;
}
