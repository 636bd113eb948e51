// Real-time jitter benchmark of the driver's loop (issue #6 "Must show"): for each configuration
// (SCHED_FIFO on/off x bounded background load on/off, plus "sleep early + spin"), first a bare
// clock_nanosleep(TIMER_ABSTIME) loop at the same rate (the machine's own floor), then the
// driver's RtLoop + Controller in real-time mode against a box over a transport (by default the
// simulator's box, skater_sim::Box + BoxRunner in real time with its own 2500 Hz clock, over UDP
// loopback in this process, its thread SCHED_FIFO when the driver's is; --bus to use an external
// box such as the sim node). Prints wake-up latency p50/p99/p99.9/max, late cycles, compute time per cycle
// and the loop thread's CPU use. Timings here are noisy: compare ratios within one run.
#include "skater_driver/rt_loop.h"

#include <skater_can/bus.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

using namespace skater_driver;

namespace
{
struct Result
{
  std::string name;
  double p50, p99, p999, max, late_pct, compute_p50, compute_p99, compute_max, cpu_pct, work_p99, work_max;
  uint64_t cycles, late, skipped;
  bool fifo;
};

void printHeader()
{
  std::printf("%-30s %4s %7s %5s %5s %7s %7s %6s %6s %6s %7s %7s %7s %7s %5s\n", "run", "fifo", "cycles", "p50", "p99",
              "p99.9", "max", "late", "late%", "cmp50", "cmp99", "cmpmax", "work99", "workmax", "cpu%");
}
void print(const Result& r)
{
  std::printf("%-30s %4s %7llu %5.0f %5.0f %7.0f %7.0f %6llu %6.3f %6.0f %7.0f %7.1f %7.0f %7.0f %5.1f\n",
              r.name.c_str(), r.fifo ? "yes" : "no", (unsigned long long)r.cycles, r.p50, r.p99, r.p999, r.max,
              (unsigned long long)r.late, r.late_pct, r.compute_p50, r.compute_p99, r.compute_max, r.work_p99,
              r.work_max, r.cpu_pct);
  std::fflush(stdout);
}

double threadCpu()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/// The floor: nothing but clock_nanosleep to absolute deadlines on CLOCK_MONOTONIC.
Result bareLoop(double seconds, double period, bool fifo, int prio, double spin_us, const std::string& name)
{
  Result res{};
  res.name = name;
  std::thread t([&] {
    if (fifo)
    {
      sched_param sp{};
      sp.sched_priority = prio;
      res.fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    }
    Histogram<5000> h;
    const int64_t per = static_cast<int64_t>(period * 1e9);
    const int64_t spin = static_cast<int64_t>(spin_us * 1e3);
    const int64_t n = static_cast<int64_t>(seconds / period);
    int64_t next = monotonicNs() + per;
    uint64_t late = 0, skipped = 0, cycles = 0;
    const double cpu0 = threadCpu();
    for (int64_t i = 0; i < n; ++i)
    {
      timespec ts{ (next - spin) / 1000000000LL, (next - spin) % 1000000000LL };
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR)
      {
      }
      int64_t w = monotonicNs();
      while (spin > 0 && w < next)
        w = monotonicNs();
      const int64_t l = w - next;
      h.record(l);
      ++cycles;
      if (l > per)
      {
        ++late;
        skipped += l / per;
        next += (l / per) * per;  // same rule as the driver: skip, no catch-up burst
        i += l / per;
      }
      next += per;
    }
    const auto s = h.snapshot();
    res.cpu_pct = 100.0 * (threadCpu() - cpu0) / seconds;
    res.cycles = cycles;
    res.p50 = s.percentile(0.5);
    res.p99 = s.percentile(0.99);
    res.p999 = s.percentile(0.999);
    res.max = s.max_us;
    res.late = late;
    res.skipped = skipped;
    res.late_pct = 100.0 * late / std::max<uint64_t>(1, cycles);
  });
  t.join();
  return res;
}

Result driverLoop(double seconds, double period, bool fifo, int prio, double spin_us, const std::string& bus_spec,
                  const std::string& name, int port_base)
{
  const skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  ControllerParams p;
  p.period = period;
  PotCalibration cal;
  for (auto& m : cal.arm)
  {
    m.gain = 5.93 / 4095;
    m.offset = 0.2;
  }
  Controller ctl(rig, p, cal);
  std::unique_ptr<skater_can::Bus> box_bus;
  std::unique_ptr<skater_sim::Box> box;
  std::unique_ptr<skater_sim::BoxRunner> runner;
  std::string spec = bus_spec;
  if (spec.empty())
  {
    const std::string a = std::to_string(port_base), b = std::to_string(port_base + 1);
    skater_can::BusOptions bo;
    bo.rx_ids = skater_can::boxRxIds();
    box_bus = skater_can::openBus("udp://127.0.0.1:" + b + "?local=" + a, bo);
    skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
    bc.lockstep = false;  // the box keeps its own 2500 Hz clock, as the hardware does
    box.reset(new skater_sim::Box(rig, skater_sim::rigConfig(rig), bc));
    runner.reset(new skater_sim::BoxRunner(*box, *box_bus));
    runner->start(fifo);  // the box is hardware on the rig: give its thread priority too
    if (!runner->warning().empty())
      std::fprintf(stderr, "box: %s\n", runner->warning().c_str());
    spec = "udp://127.0.0.1:" + a + "?local=" + b;
  }
  skater_can::BusOptions dro;
  dro.rx_ids = skater_can::driverRxIds();
  LoopConfig lc;
  lc.period = period;
  lc.sched_fifo = fifo;
  lc.priority = prio;
  lc.lock_memory = true;
  lc.spin_us = spin_us;
  RtLoop loop(ctl, skater_can::openBus(spec, dro), lc);
  loop.start();
  // hold position (the loop computes the full control law every cycle)
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Request h;
  h.type = Request::kHold;
  h.id = 1;
  loop.request(h);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  loop.clearTiming();
  const double cpu0 = loop.threadCpuSeconds();
  // drain the records like the node does
  const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  CycleRecord r;
  RawFrame f;
  while (std::chrono::steady_clock::now() < t_end)
  {
    while (loop.popRecord(r))
    {
    }
    while (loop.popFrame(f))
    {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double cpu = loop.threadCpuSeconds() - cpu0;
  loop.stop();
  if (runner)
    runner->stop();
  Result res{};
  res.name = name;
  res.fifo = loop.rtGranted();
  const TimingStats& t = loop.timing();
  const auto w = t.wake_latency.snapshot();
  const auto c = t.compute.snapshot();
  res.cycles = t.cycles.load();
  res.p50 = w.percentile(0.5);
  res.p99 = w.percentile(0.99);
  res.p999 = w.percentile(0.999);
  res.max = w.max_us;
  res.late = t.late.load();
  res.skipped = t.skipped.load();
  res.late_pct = 100.0 * res.late / std::max<uint64_t>(1, res.cycles);
  res.compute_p50 = c.percentile(0.5);
  // sub-microsecond resolution for compute: mean and max are exact, percentiles are 1 us bins
  res.compute_p99 = c.percentile(0.99);
  res.compute_max = c.max_us;
  const auto wk = t.work.snapshot();
  res.work_p99 = wk.percentile(0.99);
  res.work_max = wk.max_us;
  res.cpu_pct = 100.0 * cpu / seconds;
  if (ctl.faults())
    std::printf("  (driver faults during the run: %s)\n", faultNames(ctl.faults()).c_str());
  return res;
}

/// Bounded background load: `threads` threads busy `duty` of every 10 ms at normal priority.
struct Load
{
  std::atomic<bool> stop{ false };
  std::vector<std::thread> th;
  void start(int threads, double duty)
  {
    for (int i = 0; i < threads; ++i)
      th.emplace_back([this, duty] {
        while (!stop)
        {
          const int64_t t0 = monotonicNs();
          volatile double x = 1.0;
          while (monotonicNs() - t0 < static_cast<int64_t>(duty * 1e7))
            x = x * 1.0000001 + 1e-9;
          std::this_thread::sleep_for(std::chrono::nanoseconds(static_cast<int64_t>((1 - duty) * 1e7)));
        }
      });
  }
  void end()
  {
    stop = true;
    for (auto& t : th)
      t.join();
    th.clear();
  }
};
}  // namespace

int main(int argc, char** argv)
{
  double seconds = 60.0, rate = 2500.0, duty = 0.7, spin_us = 60.0;
  int prio = 80, load_threads = 1;
  std::string bus, only;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seconds")
      seconds = std::atof(next().c_str());
    else if (a == "--rate")
      rate = std::atof(next().c_str());
    else if (a == "--priority")
      prio = std::atoi(next().c_str());
    else if (a == "--load-threads")
      load_threads = std::atoi(next().c_str());
    else if (a == "--load-duty")
      duty = std::atof(next().c_str());
    else if (a == "--spin-us")
      spin_us = std::atof(next().c_str());
    else if (a == "--bus")
      bus = next();
    else if (a == "--only")
      only = next();
    else
    {
      std::printf("usage: jitter_bench [--seconds S=60] [--rate HZ=2500] [--priority P=80] [--load-threads N=1]\n"
                  "       [--load-duty D=0.7] [--spin-us US=60] [--bus SPEC (external box, e.g. the simulator)]\n"
                  "       [--only idle|load|spin]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  const double period = 1.0 / rate;
  std::printf("jitter_bench: %.0f Hz, %.0f s per run, box: %s, %u CPUs, background load: %d thread(s) at %.0f %% "
              "duty\n",
              rate, seconds, bus.empty() ? "emulation over UDP loopback (in process)" : bus.c_str(),
              std::thread::hardware_concurrency(), load_threads, duty * 100);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::printf("(mlockall refused: %s)\n", std::strerror(errno));
  std::printf("latency = wake-up - deadline; late = woke more than one period (%.0f us) after the deadline;\n"
              "all times in us; cmp = control computation per cycle (controller step + encode, 1 us bins: 1 = under 1 "
              "us);\n"
              "work = whole cycle after wake-up incl. UDP receive/send syscalls; cpu%% = loop thread CPU time / wall "
              "time\n",
              period * 1e6);
  printHeader();
  int port = 21000;
  for (int with_load = 0; with_load < 2; ++with_load)
  {
    if (!only.empty() && only != (with_load ? "load" : "idle"))
      continue;
    Load load;
    if (with_load)
      load.start(load_threads, duty);
    const std::string tag = with_load ? " +load" : "";
    for (int fifo = 1; fifo >= 0; --fifo)
    {
      print(bareLoop(seconds, period, fifo, prio, 0.0, std::string("bare clock_nanosleep") + tag));
      print(driverLoop(seconds, period, fifo, prio, 0.0, bus, std::string("driver") + tag, port));
      port += 2;
    }
    if (with_load)
      load.end();
  }
  if (only.empty() || only == "spin")
  {
    print(
        bareLoop(seconds, period, true, prio, spin_us, "bare sleep-early+spin " + std::to_string(int(spin_us)) + "us"));
    print(driverLoop(seconds, period, true, prio, spin_us, bus,
                     "driver sleep-early+spin " + std::to_string(int(spin_us)) + "us", port));
  }
  return 0;
}
