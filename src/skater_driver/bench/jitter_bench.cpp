// Real-time jitter benchmark of the driver's loop (issue #6 "Must show", issue 15 part 1). For each
// configuration (SCHED_FIFO on/off x background load off/on, the load being N busy-loop processes
// at normal priority), alternating short runs of the bare floor and of the driver, same settings:
// the floor is a bare clock_nanosleep(TIMER_ABSTIME) loop at the same rate; the driver is its
// RtLoop + Controller in real-time mode against a box over a transport (by default the
// simulator's box, skater_sim::Box + BoxRunner in real time with its own 2500 Hz clock, over UDP
// loopback in this process, its thread SCHED_FIFO when the driver's is; --bus to use an external
// box such as the sim node). Each pair gives the ratios driver/floor of the p99 wake-up latency
// and of the late-cycle share; the medians of those ratios over the pairs survive a noisy VM
// where absolute figures drift between runs. Prints figures; no thresholds.
#include "skater_driver/config.h"
#include "skater_driver/rt_loop.h"

#include <skater_can/bus.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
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
  uint64_t stalls;  ///< wake-ups late by the watchdog's tolerance or more (kStallUs)
  bool fifo;
  std::string faults;        ///< faults the driver latched during the run (empty: none)
  double first_fault = 0.0;  ///< [s] into the run when the first latched (0: in the warm-up)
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
  if (!r.faults.empty())
    std::printf("  (driver faults during the run: %s; the first %.2f s into it)\n", r.faults.c_str(), r.first_fault);
  std::fflush(stdout);
}

/// A wake-up this late stops the box (its watchdog: safety/max_missed_frames 5 x 400 us, the
/// shipped defaults): counted per run, for floor and driver alike.
constexpr double kStallUs = 2000.0;
template <class Snapshot>
uint64_t stallsOf(const Snapshot& s)
{
  uint64_t n = 0;
  for (std::size_t i = static_cast<std::size_t>(kStallUs); i < s.bins.size(); ++i)
    n += s.bins[i];
  return n;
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
    const int64_t nw = static_cast<int64_t>(0.3 / period);  // warm-up, as the driver's 0.3 s before measuring
    const int64_t n = nw + static_cast<int64_t>(seconds / period);
    int64_t next = monotonicNs() + per;
    uint64_t late = 0, skipped = 0, cycles = 0;
    double cpu0 = threadCpu();
    bool measuring = false;
    for (int64_t i = 0; i < n; ++i)
    {
      if (!measuring && i >= nw)
      {
        measuring = true;
        h.clear();
        late = skipped = cycles = 0;
        cpu0 = threadCpu();
      }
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
    res.stalls = stallsOf(s);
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
  // the node's configuration: driver.yaml's values are the defaults (test_config checks it)
  const skater_params::ParamMap none;
  const DriverConfig dc = DriverConfig::load(skater_params::ParamReader(none), rig);
  ControllerParams p = dc.controller;
  p.period = period;
  PotCalibration cal;
  cal.arm = dc.nominal_pot;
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
    // the arms at the middle of their ranges, as the sim node starts them (at 0 the pots would
    // read below their range: pot_out_of_range)
    auto mid = [&](int i) {
      const auto& l = rig.limits.at(rig.joint_names[i]);
      return 0.5 * (l.lower + l.upper);
    };
    box->physics().reset(skater_sim::Vec3(0.0, mid(0), mid(1)));
    runner.reset(new skater_sim::BoxRunner(*box, *box_bus));
    runner->start(fifo);  // the box is hardware on the rig: give its thread priority too
    if (!runner->warning().empty())
      std::fprintf(stderr, "box: %s\n", runner->warning().c_str());
    spec = "udp://127.0.0.1:" + a + "?local=" + b;
  }
  skater_can::BusOptions dro;
  dro.rx_ids = skater_can::driverRxIds();
  LoopConfig lc = dc.loop;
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
  const auto t_start = std::chrono::steady_clock::now();
  double first_fault = -1.0;  // [s] into the measurement (0: latched during the warm-up)
  while (std::chrono::steady_clock::now() < t_end)
  {
    while (loop.popRecord(r))
    {
    }
    Event ev;
    while (loop.popEvent(ev))
      if (ev.type == Event::kFault && first_fault < 0)
        first_fault = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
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
  res.stalls = stallsOf(w);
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
  {
    res.faults = faultNames(ctl.faults());
    res.first_fault = std::max(0.0, first_fault);
  }
  return res;
}

/// Background load: `n` busy-loop processes at normal priority (not niced), spinning without
/// sleeping, like `while :; do :; done` in a shell; separate processes, so that the scheduler's
/// autogroups and the process's own mlockall do not favour them.
struct BusyLoops
{
  std::vector<pid_t> pids;
  void start(int n)
  {
    for (int i = 0; i < n; ++i)
    {
      const pid_t pid = fork();
      if (pid == 0)
      {
        munlockall();
        volatile uint64_t x = 0;
        for (;;)
          x = x + 1;
      }
      if (pid > 0)
        pids.push_back(pid);
    }
  }
  void end()
  {
    for (pid_t p : pids)
    {
      kill(p, SIGKILL);
      waitpid(p, nullptr, 0);
    }
    pids.clear();
  }
  ~BusyLoops()
  {
    end();
  }
};

double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Late-cycle share with one late cycle added to each side (so that a run without any late cycle
/// gives a finite ratio; with 12 500 cycles per 5 s run, one cycle is 0.008 %).
double lateShare(const Result& r)
{
  return (r.late + 1.0) / std::max<uint64_t>(1, r.cycles);
}

std::string loadavg()
{
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f)
    return "?";
  char buf[128] = { 0 };
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  std::string s = ok ? buf : "?";
  // the three averages only
  std::size_t sp = 0;
  for (int k = 0; k < 3 && sp != std::string::npos; ++k)
    sp = s.find(' ', sp + 1);
  return s.substr(0, sp);
}

struct Summary
{
  std::string name;
  std::vector<double> bare_p99, drv_p99, ratio_p99, bare_late, drv_late, ratio_late, bare_max, drv_max;
  uint64_t bare_stalls = 0, drv_stalls = 0;
  uint64_t bare_late_n = 0, drv_late_n = 0, bare_cycles = 0, drv_cycles = 0;  ///< pooled over the pairs
  double bare_s = 0.0, drv_s = 0.0;                                           ///< measured seconds
  int faulted_runs = 0;
  std::string faults;
};
}  // namespace

int main(int argc, char** argv)
{
  double seconds = 5.0, rate = 2500.0, spin_us = 0.0;
  int prio = 80, busy = 2, pairs = 10, port = 21000;
  bool quiet = false;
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
    else if (a == "--pairs")
      pairs = std::atoi(next().c_str());
    else if (a == "--rate")
      rate = std::atof(next().c_str());
    else if (a == "--priority")
      prio = std::atoi(next().c_str());
    else if (a == "--busy")
      busy = std::atoi(next().c_str());
    else if (a == "--spin-us")
      spin_us = std::atof(next().c_str());
    else if (a == "--bus")
      bus = next();
    else if (a == "--port")
      port = std::atoi(next().c_str());
    else if (a == "--only")
      only = next();
    else if (a == "--quiet")
      quiet = true;
    else
    {
      std::printf("usage: jitter_bench [--pairs N=10] [--seconds S=5 (per run)] [--busy N=2 (busy loops of the +load "
                  "runs)]\n"
                  "       [--only fifo|nofifo|idle|load|fifo-idle|fifo-load|nofifo-idle|nofifo-load] [--rate HZ=2500]\n"
                  "       [--priority P=80] [--spin-us US=0] [--bus SPEC (external box, e.g. the simulator)]\n"
                  "       [--port BASE=21000 (UDP pair of the in-process box)] [--quiet (summaries only)]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  const double period = 1.0 / rate;
  std::printf("jitter_bench: %.0f Hz, %d pairs x (%.0f s floor, %.0f s driver) per configuration, order alternating, "
              "box: %s, %u CPUs, load: %d busy loop(s), spin %.0f us, load average %s\n",
              rate, pairs, seconds, seconds,
              bus.empty() ? "the simulator's Box + BoxRunner over UDP loopback (in process)" : bus.c_str(),
              std::thread::hardware_concurrency(), busy, spin_us, loadavg().c_str());
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::printf("(mlockall refused: %s)\n", std::strerror(errno));
  std::printf("latency = wake-up - deadline; late = woke more than one period (%.0f us) after the deadline;\n"
              "all times in us; cmp = control computation per cycle (controller step + encode, 1 us bins: 1 = under 1 "
              "us);\n"
              "work = whole cycle after wake-up incl. UDP receive/send syscalls; cpu%% = loop thread CPU time / wall "
              "time\n",
              period * 1e6);
  if (!quiet)
    printHeader();
  std::vector<Summary> sums;
  int run = 0;
  for (int with_load = 0; with_load < 2; ++with_load)
    for (int fifo = 1; fifo >= 0; --fifo)
    {
      const std::string f = fifo ? "fifo" : "nofifo", l = with_load ? "load" : "idle";
      if (!only.empty() && only != f && only != l && only != f + "-" + l)
        continue;
      BusyLoops load;
      if (with_load)
        load.start(busy);
      Summary sum;
      sum.name = std::string(fifo ? "SCHED_FIFO" : "SCHED_OTHER") +
                 (with_load ? " +" + std::to_string(busy) + " busy" : " idle");
      const std::string tag = with_load ? " +load" : "";
      for (int k = 0; k < pairs; ++k)
      {
        Result b, d;
        auto runBare = [&] { b = bareLoop(seconds, period, fifo, prio, spin_us, "bare" + tag); };
        auto runDriver = [&] {
          const int pb = port + 2 * (run++ % 8);
          d = driverLoop(seconds, period, fifo, prio, spin_us, bus, "driver" + tag, pb);
        };
        if (k % 2 == 0)
        {
          runBare();
          runDriver();
        }
        else
        {
          runDriver();
          runBare();
        }
        if (!quiet)
        {
          print(b);
          print(d);
        }
        sum.bare_p99.push_back(b.p99);
        sum.drv_p99.push_back(d.p99);
        sum.ratio_p99.push_back(d.p99 / std::max(1.0, b.p99));
        sum.bare_late.push_back(100.0 * b.late / std::max<uint64_t>(1, b.cycles));
        sum.drv_late.push_back(d.late_pct);
        sum.ratio_late.push_back(lateShare(d) / lateShare(b));
        sum.bare_max.push_back(b.max);
        sum.bare_late_n += b.late;
        sum.drv_late_n += d.late;
        sum.bare_cycles += b.cycles;
        sum.drv_cycles += d.cycles;
        sum.bare_stalls += b.stalls;
        sum.drv_stalls += d.stalls;
        sum.bare_s += b.cycles * period;
        sum.drv_s += d.cycles * period;
        sum.drv_max.push_back(d.max);
        if (!d.faults.empty())
        {
          ++sum.faulted_runs;
          if (sum.faults.find(d.faults) == std::string::npos)
            sum.faults += (sum.faults.empty() ? "" : "; ") + d.faults;
        }
      }
      sums.push_back(sum);
    }
  std::printf("\nmedians over %d pairs (ratio = median of the per-pair ratios driver/floor; late-share ratio with one "
              "late cycle added to each side), load average at the end %s\n",
              pairs, loadavg().c_str());
  std::printf("%-24s %9s %9s %9s %10s %9s %10s %9s %9s %11s %11s %s\n", "configuration", "p99 bare", "p99 drv",
              "p99 ratio", "late% bare", "late% drv", "late ratio", "max bare", "max drv", "stalls bare", "stalls drv",
              "driver runs with a fault");
  for (const auto& s : sums)
    std::printf("%-24s %9.0f %9.0f %9.2f %10.3f %9.3f %10.2f %9.0f %9.0f %11.1f %11.1f %d/%zu%s%s\n", s.name.c_str(),
                median(s.bare_p99), median(s.drv_p99), median(s.ratio_p99), median(s.bare_late), median(s.drv_late),
                median(s.ratio_late), median(s.bare_max), median(s.drv_max), 600.0 * s.bare_stalls / s.bare_s,
                600.0 * s.drv_stalls / s.drv_s, s.faulted_runs, s.ratio_p99.size(), s.faults.empty() ? "" : ": ",
                s.faults.c_str());
  std::printf("(stalls = wake-ups late by %.0f us or more, the box watchdog's tolerance, per 10 min of measured "
              "time)\n",
              kStallUs);
  // Late cycles are rare events (a few per run): pooled over the pairs, their ratio has a Poisson
  // error that the per-pair median hides; 95 % interval of a ratio of two Poisson rates,
  // exp(+-1.96 sqrt(1/x + 1/y)) (log-normal approximation; counts + 0.5 when one is small)
  std::printf("\nlate cycles pooled over the pairs: floor, driver, ratio of the shares (95 %% interval)\n");
  for (const auto& s : sums)
  {
    const double x = s.bare_late_n + 0.5, y = s.drv_late_n + 0.5;
    const double ratio = (y / std::max<uint64_t>(1, s.drv_cycles)) / (x / std::max<uint64_t>(1, s.bare_cycles));
    const double w = 1.96 * std::sqrt(1.0 / x + 1.0 / y);
    std::printf("%-24s %6llu of %9llu (%.4f %%)  %6llu of %9llu (%.4f %%)  %.2f (%.2f .. %.2f)\n", s.name.c_str(),
                static_cast<unsigned long long>(s.bare_late_n), static_cast<unsigned long long>(s.bare_cycles),
                100.0 * s.bare_late_n / std::max<uint64_t>(1, s.bare_cycles),
                static_cast<unsigned long long>(s.drv_late_n), static_cast<unsigned long long>(s.drv_cycles),
                100.0 * s.drv_late_n / std::max<uint64_t>(1, s.drv_cycles), ratio, ratio * std::exp(-w),
                ratio * std::exp(w));
  }
  return 0;
}
