// The real-time loop thread (rt_loop.h).
#include "skater_driver/rt_loop.h"

#include <skater_can/codec.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/utsname.h>
#include <time.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace skater_driver
{
int64_t monotonicNs()
{
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

uint32_t linkFaultsToDriver(uint16_t f)
{
  namespace lf = skater_can::link_fault;
  uint32_t d = 0;
  if (f & lf::kHeartbeatLost)
    d |= fault::kHeartbeatLost;
  if (f & lf::kVersion)
    d |= fault::kVersion;
  if (f & lf::kBoxReset)
    d |= fault::kBoxReset;
  if (f & lf::kForeignCommand)
    d |= fault::kForeignCommander;
  if (f & lf::kEncoderJump)
    d |= fault::kSensorJump;
  return d;
}

namespace
{
timespec toTimespec(int64_t ns)
{
  timespec ts;
  ts.tv_sec = ns / 1000000000LL;
  ts.tv_nsec = ns % 1000000000LL;
  return ts;
}
}  // namespace

RtLoop::RtLoop(Controller& controller, std::unique_ptr<skater_can::Bus> bus, const LoopConfig& cfg)
  : ctl_(controller)
  , bus_(std::move(bus))
  , cfg_(cfg)
  , bus_desc_(bus_ ? bus_->description() : "")
  , requests_(64)
  , events_(256)
  , records_(cfg.record_queue)
  , frames_(cfg.record_queue * 3)
  , link_(cfg.link)
{
  if (!bus_)
    throw std::invalid_argument("RtLoop needs a bus");
  if (!cfg_.lockstep && cfg_.startup_check > 0.0 && cfg_.period > 0.0)
    startup_latency_.resize(static_cast<std::size_t>(std::ceil(cfg_.startup_check / cfg_.period)));
}

RtLoop::~RtLoop()
{
  stop();
}

std::string RtLoop::warnings() const
{
  std::lock_guard<std::mutex> l(warn_mutex_);
  return warnings_;
}

SchedulingReport RtLoop::schedulingReport() const
{
  SchedulingInput in;
  in.lockstep = cfg_.lockstep;
  in.fifo_requested = cfg_.sched_fifo;
  in.fifo_granted = rt_granted_.load();
  in.priority = cfg_.priority;
  in.memory_locked = !cfg_.lock_memory || mem_locked_.load();
  in.cpu = cfg_.cpu;
  in.period = cfg_.period;
  in.max_missed_frames = cfg_.link.max_missed;
  if (!cfg_.lockstep)
  {
    in.kernel_preemption = readKernelPreemption();
    const std::size_t n = startup_count_.load(std::memory_order_acquire);
    if (startup_latency_.empty() || n < startup_latency_.size())
    {
      SchedulingReport r;
      r.cycles = n;
      r.ready = startup_latency_.empty();  // off: nothing to wait for
      r.text = startup_latency_.empty() ? "scheduling check: off (startup_check 0)" :
                                          "scheduling check: measuring the first cycles";
      return r;
    }
    in.wake_latency_ns.assign(startup_latency_.begin(), startup_latency_.begin() + n);
  }
  return assessScheduling(in);
}

namespace
{
const char* const kGrantFifo = "grant SCHED_FIFO: rtprio limits in /etc/security/limits.d (@realtime - rtprio 90, "
                               "memlock unlimited) or setcap "
                               "cap_sys_nice,cap_ipc_lock+ep on the driver binary (README \"Real time without root\")";

std::string us(double v)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.0f us", v);
  return b;
}
}  // namespace

SchedulingReport assessScheduling(const SchedulingInput& in)
{
  SchedulingReport r;
  r.ready = true;
  const double hz = in.period > 0.0 ? 1.0 / in.period : 0.0;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.0f Hz", hz);
  if (in.lockstep)
  {
    r.text = "scheduling check: lockstep, paced by the box's answers: no real-time scheduling needed";
    return r;
  }
  const int frames = std::max(1, in.max_missed_frames);
  r.tolerated_us = frames * in.period * 1e6;
  std::vector<int64_t> v = in.wake_latency_ns;
  r.cycles = v.size();
  uint64_t late = 0;
  for (int64_t l : v)
    if (l > static_cast<int64_t>(in.period * 1e9))
      ++late;
  if (!v.empty())
  {
    std::sort(v.begin(), v.end());
    const std::size_t i99 = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * v.size())) - 1);
    r.p99_us = std::max<int64_t>(0, v[i99]) * 1e-3;
    r.max_us = std::max<int64_t>(0, v.back()) * 1e-3;
    r.late_pct = 100.0 * late / v.size();
  }
  const bool fifo = in.fifo_requested && in.fifo_granted;
  const bool slow = !v.empty() && (r.p99_us >= r.tolerated_us || r.max_us >= r.tolerated_us);
  const bool kernel = in.kernel_preemption == "none" || in.kernel_preemption == "voluntary";
  r.ok = fifo && !slow && !kernel;
  char fig[256];
  std::snprintf(fig, sizeof fig,
                "first %zu cycles: wake-up latency p99 %.0f us, max %.0f us, %.2f %% late; tolerated %.0f us "
                "(safety/max_missed_frames %d x %.0f us)",
                r.cycles, r.p99_us, r.max_us, r.late_pct, r.tolerated_us, frames, in.period * 1e6);
  std::string sched = !in.fifo_requested ? "SCHED_FIFO not requested (~sched_fifo false)" :
                      in.fifo_granted    ? "SCHED_FIFO " + std::to_string(in.priority) + " granted" :
                                           "SCHED_FIFO " + std::to_string(in.priority) + " refused";
  if (!in.memory_locked)
    sched += ", mlockall refused";
  if (in.cpu >= 0)
    sched += ", pinned to cpu " + std::to_string(in.cpu);
  sched += ", kernel preemption " + (in.kernel_preemption.empty() ? std::string("unknown") : in.kernel_preemption);
  if (r.ok)
  {
    r.text = "scheduling check: " + sched + "; " + fig + ": can hold " + rate;
    return r;
  }
  std::string why, fix;
  if (!fifo)
  {
    why += in.fifo_requested ? "SCHED_FIFO was refused" : "SCHED_FIFO was not requested";
    why += " (under load the default scheduler wakes the loop milliseconds late)";
    fix += in.fifo_requested ? kGrantFifo : "set ~sched_fifo true";
  }
  if (slow)
  {
    if (!why.empty())
      why += "; ";
    why += std::string(r.max_us >= r.tolerated_us && r.p99_us < r.tolerated_us ? "a wake-up " + us(r.max_us) :
                                                                                 "the p99 wake-up " + us(r.p99_us)) +
           " late reached the " + us(r.tolerated_us) +
           " the box's watchdog tolerates (it trips: box_fault, missing_frames)";
    if (!fix.empty())
      fix += "; ";
    fix += in.cpu >= 0 ? "keep other work off cpu " + std::to_string(in.cpu) + " (isolcpus, fewer jobs)" :
                         "give the loop a core of its own (~cpu N, with isolcpus=N or fewer other jobs)";
    fix += "; a kernel that preempts its own code for the loop (boot a PREEMPT_DYNAMIC kernel with preempt=full, "
           "or a PREEMPT_RT kernel)";
    fix += "; or tolerate longer stalls: safety/max_missed_frames with the box's watchdog raised to match "
           "(the simulator's ~watchdog_ms)";
  }
  if (kernel && !slow)
  {
    if (!why.empty())
      why += "; ";
    why += "this kernel does not preempt its own code (preemption " + in.kernel_preemption +
           "): the loop waits out the kernel's work, stalls of milliseconds that a first second rarely shows";
    if (!fix.empty())
      fix += "; ";
    fix += "a kernel that preempts its own code (boot a PREEMPT_DYNAMIC kernel with preempt=full, or a PREEMPT_RT "
           "kernel); or tolerate longer stalls: safety/max_missed_frames with the box's watchdog raised to match";
  }
  fix += "; against the simulator, clock:=lockstep (sim and driver) cannot miss frames";
  r.text = "scheduling check: cannot hold " + std::string(rate) + " reliably: " + why + ". " + sched + "; " + fig +
           ". Fix: " + fix;
  return r;
}

bool RtLoop::request(const Request& r)
{
  std::lock_guard<std::mutex> l(producer_mutex_);
  return requests_.push(r);
}

bool RtLoop::popEvent(Event& e)
{
  std::lock_guard<std::mutex> l(consumer_mutex_);
  return events_.pop(e);
}

double RtLoop::now() const
{
  if (cfg_.lockstep)
    return double(cycle_.load()) * cfg_.period;
  return (monotonicNs() - t0_ns_.load()) * 1e-9;
}

bool RtLoop::stoppedRecord(CycleRecord& out) const
{
  std::lock_guard<std::mutex> l(stopped_readers_);  // readers only: the loop writes lock-free
  return stopped_.read(out);
}

void RtLoop::grantUntilStill(uint64_t step, double step_s, double max_s, double still_velocity, double still_time)
{
  std::lock_guard<std::mutex> l(grant_mutex_);
  const uint64_t from = std::max(granted_.load(), cycle_.load());
  settle_from_ = from;
  settle_step_ = std::max<uint64_t>(1, step);
  settle_step_s_ = step_s;
  settle_max_s_ = max_s;
  settle_velocity_ = still_velocity;
  settle_time_ = still_time;
  settle_waited_ = 0.0;
  settle_quiet_ = 0.0;
  settle_still_.store(false);
  settle_active_.store(true, std::memory_order_release);
  granted_.store(from + settle_step_);
}

uint64_t RtLoop::grant(uint64_t cycles)
{
  std::lock_guard<std::mutex> l(grant_mutex_);
  const uint64_t from = std::max(granted_.load(), cycle_.load());
  granted_.store(from + cycles);
  return from + cycles;
}

void RtLoop::start()
{
  if (running_)
    return;
  stop_ = false;
  running_ = true;
  t0_ns_ = monotonicNs();
  try
  {
    thread_ = std::thread(&RtLoop::run, this);
  }
  catch (const std::exception& e)
  {
    running_ = false;
    throw std::runtime_error(std::string("cannot start the real-time loop thread: ") + e.what());
  }
}

double RtLoop::threadCpuSeconds() const
{
  if (!thread_.joinable())
    return cpu_seconds_at_stop_;
  clockid_t id;
  timespec ts;
  if (pthread_getcpuclockid(const_cast<std::thread&>(thread_).native_handle(), &id) != 0 || clock_gettime(id, &ts) != 0)
    return 0.0;
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void RtLoop::stop()
{
  if (thread_.joinable())
    cpu_seconds_at_stop_ = threadCpuSeconds();
  stop_ = true;
  if (thread_.joinable())
    thread_.join();
  running_ = false;
}

void RtLoop::setupThread()
{
  std::string w;
  if (cfg_.lock_memory)
  {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      mem_locked_ = true;
    else
      w += std::string("mlockall refused (") + std::strerror(errno) + "): page faults may delay the loop; ";
  }
  if (cfg_.cpu >= 0)
  {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cfg_.cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
      w += "CPU affinity to cpu " + std::to_string(cfg_.cpu) + " refused; ";
  }
  if (cfg_.sched_fifo)
  {
    sched_param sp{};
    sp.sched_priority = cfg_.priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0)
      rt_granted_ = true;
    else
      w += std::string("SCHED_FIFO priority ") + std::to_string(cfg_.priority) + " refused (" + std::strerror(rc) +
           "): running with the default scheduler, expect more jitter (needs CAP_SYS_NICE or rtprio limits)";
  }
  // pre-fault a stack region so the first cycles do not take page faults
  volatile char stack[64 * 1024];
  for (std::size_t i = 0; i < sizeof stack; i += 4096)
    stack[i] = 0;
  std::lock_guard<std::mutex> l(warn_mutex_);  // before the first cycle; never taken afterwards
  warnings_ = w;
}

void RtLoop::pushFrame(const skater_can::Frame& f, bool tx)
{
  RawFrame r;
  r.frame = f;
  r.tx = tx;
  r.cycle = cycle_.load(std::memory_order_relaxed) + 1;  // = CycleRecord::cycle of this iteration
  if (!frames_.push(r))
    counters_.frames_dropped.fetch_add(1, std::memory_order_relaxed);
}

bool RtLoop::noteBusEvent(const skater_can::ReceiveResult& rr, bool& bus_off)
{
  using skater_can::BusEvent;
  counters_.bus_events.fetch_add(1, std::memory_order_relaxed);
  if (rr.event == BusEvent::kBusOff || rr.event == BusEvent::kInterfaceDown)
    bus_off = true;
  if (rr.event == BusEvent::kRestarted || rr.event == BusEvent::kReopened)
    bus_off = false;
  return rr.status != skater_can::ReceiveStatus::kError;
}

void RtLoop::processFrame(const skater_can::Frame& f, CycleInput& in)
{
  using namespace skater_can;
  pushFrame(f, false);
  const std::chrono::nanoseconds now(static_cast<int64_t>(now_s_ * 1e9));
  switch (link_.onFrame(f, now))
  {
    case LinkEvent::kFreshSensor:
      counters_.sensor_frames.fetch_add(1, std::memory_order_relaxed);
      in.have_sensor = true;
      in.sensor = link_.lastSensor();
      in.encoder_count = link_.encoderCount();
      return;
    case LinkEvent::kLateSensor:
    case LinkEvent::kRepeatedSensor:
    case LinkEvent::kForeignSensor:
      counters_.sensor_frames.fetch_add(1, std::memory_order_relaxed);
      counters_.stale_frames.fetch_add(1, std::memory_order_relaxed);
      in.stale_sensor = true;
      return;
    case LinkEvent::kHeartbeat:
      counters_.heartbeats.fetch_add(1, std::memory_order_relaxed);
      counters_.box_fault_flags.store(link_.lastHeartbeat().fault_flags, std::memory_order_relaxed);
      counters_.box_state.store(static_cast<uint8_t>(link_.lastHeartbeat().state), std::memory_order_relaxed);
      return;
    case LinkEvent::kEmergency:
      counters_.emergencies.fetch_add(1, std::memory_order_relaxed);
      counters_.box_fault_flags.store(link_.lastEmergency().fault_flags, std::memory_order_relaxed);
      return;
    case LinkEvent::kVersionMismatch:
    case LinkEvent::kInvalid:
    case LinkEvent::kIgnored:
      counters_.decode_errors.fetch_add(1, std::memory_order_relaxed);
      return;
    case LinkEvent::kForeignCommand:
      return;  // counted by the link, latched as foreign_commander at endCycle
  }
}

void RtLoop::run()
{
  setupThread();
  Pacing pace;
  pace.period_ns = static_cast<int64_t>(cfg_.period * 1e9 + 0.5);
  pace.spin_ns = static_cast<int64_t>(cfg_.spin_us * 1e3);
  pace.next = monotonicNs() + pace.period_ns;
  bool sent_any = false, bus_off = false;
  double last_time = 0.0;
  skater_can::CommandFrame cmd;
  CycleRecord rec;
  while (!stop_.load(std::memory_order_relaxed))
  {
    // 1. wait for the cycle: the clock's deadline, or the box's answer (lockstep)
    CycleInput in;
    int64_t late_ns = 0, wake;
    if (!cfg_.lockstep)
    {
      wake = waitDeadline(pace, late_ns);
      in.time = (wake - t0_ns_.load(std::memory_order_relaxed)) * 1e-9;
      now_s_ = in.time;
      receiveQueued(in, bus_off, 16, true);  // the answer to the last command wins
    }
    else
    {
      if (cfg_.gated && !waitForWork(rec))
        break;
      wake = monotonicNs();
      in.time = double(cycle_.load(std::memory_order_relaxed)) * cfg_.period;
      now_s_ = in.time;
      if (sent_any)
        waitAnswer(wake, in, bus_off);
    }
    // 2. the cycle: link rules, requests, controller, command
    const int64_t t_compute0 = monotonicNs();
    in.dt = in.time - last_time;
    if (!(in.dt > 0.0))
      in.dt = cfg_.period;
    last_time = in.time;
    in.bus_off = bus_off;
    const std::chrono::nanoseconds now_ns(static_cast<int64_t>(in.time * 1e9));
    endLinkCycle(in, now_ns);
    Request req;
    for (int k = 0; k < 8 && requests_.pop(req); ++k)
      ctl_.handle(req);
    ctl_.step(in, cmd, rec);
    skater_can::Frame frame;
    const bool encoded = link_.makeCommand(cmd.setpoint, cmd.enable, cmd.estop, cmd.clear_fault, now_ns, frame).ok();
    const int64_t t_compute1 = monotonicNs();
    if (encoded)
      send(frame, rec);
    sent_any = true;
    // 3. hand off: events, timing, the record; the gated clock's settle rule
    Event ev;
    while (ctl_.popEvent(ev))
      events_.push(ev);
    const int64_t t_end = monotonicNs();
    rec.wake_latency_ns = static_cast<uint32_t>(std::max<int64_t>(0, late_ns));
    rec.compute_ns = static_cast<uint32_t>(t_compute1 - t_compute0);
    timing_.compute.record(t_compute1 - t_compute0);
    timing_.work.record(t_end - wake);
    timing_.cycles.fetch_add(1, std::memory_order_relaxed);
    if (!records_.push(rec))
      counters_.records_dropped.fetch_add(1, std::memory_order_relaxed);
    const uint64_t done_cycles = cycle_.fetch_add(1, std::memory_order_relaxed) + 1;
    if (cfg_.gated)
      settleStep(done_cycles, rec);
    if (!cfg_.lockstep)
    {
      pace.next += pace.period_ns;
      if (t_end > pace.next)
        timing_.overruns.fetch_add(1, std::memory_order_relaxed);
    }
  }
  // leave the motors off
  skater_can::Frame frame;
  if (link_
          .makeCommand({ { 0, 0 } }, false, false, false, std::chrono::nanoseconds(static_cast<int64_t>(now_s_ * 1e9)),
                       frame)
          .ok())
    bus_->send(frame);
}

int64_t RtLoop::waitDeadline(Pacing& p, int64_t& late_ns)
{
  // real time: sleep to the absolute deadline (optionally wake early and spin the rest)
  const timespec ts = toTimespec(p.next - p.spin_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR)
  {
  }
  int64_t wake = monotonicNs();
  while (p.spin_ns > 0 && wake < p.next)
    wake = monotonicNs();
  const int64_t late = wake - p.next;
  late_ns = late;
  timing_.wake_latency.record(late);
  const std::size_t k = startup_count_.load(std::memory_order_relaxed);
  if (k < startup_latency_.size())
  {
    startup_latency_[k] = late;
    startup_count_.store(k + 1, std::memory_order_release);
  }
  if (p.last_wake)
    timing_.period.record(wake - p.last_wake);
  p.last_wake = wake;
  if (late > p.period_ns)
  {
    // late by more than a period: skip the missed deadlines, never send a catch-up burst
    const int64_t missed = late / p.period_ns;
    timing_.late.fetch_add(1, std::memory_order_relaxed);
    timing_.skipped.fetch_add(static_cast<uint64_t>(missed), std::memory_order_relaxed);
    p.next += missed * p.period_ns;
  }
  return wake;
}

void RtLoop::receiveQueued(CycleInput& in, bool& bus_off, int max, bool note_events)
{
  using skater_can::ReceiveStatus;
  skater_can::Frame frame;
  for (int k = 0; k < max; ++k)
  {
    const skater_can::ReceiveResult rr = bus_->receive(frame, std::chrono::nanoseconds(0));
    if (rr.status == ReceiveStatus::kFrame)
      processFrame(frame, in);
    else if (!note_events || rr.status == ReceiveStatus::kTimeout || !noteBusEvent(rr, bus_off))
      break;
  }
}

bool RtLoop::waitForWork(const CycleRecord& last)
{
  // the clock stands still until there is work: nothing another node does (planning, deciding,
  // subscribing) turns into simulated time
  bool waited = false;
  while (!stop_.load(std::memory_order_relaxed) && !ctl_.busy() &&
         cycle_.load(std::memory_order_relaxed) >= granted_.load(std::memory_order_acquire) && requests_.size() == 0)
  {
    if (!waited)
    {
      if (cycle_.load(std::memory_order_relaxed) > 0)
        stopped_.write(last);  // the last cycle's, lock-free
      idle_.store(true, std::memory_order_release);
    }
    waited = true;
    const timespec ts{ 0, 100000 };  // 0.1 ms: polled, the loop takes no lock
    clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
  }
  idle_.store(false, std::memory_order_release);
  return !stop_.load(std::memory_order_relaxed);
}

void RtLoop::waitAnswer(int64_t wake, CycleInput& in, bool& bus_off)
{
  using skater_can::ReceiveStatus;
  // lockstep: wait for the box's answer to the last command; the cycle count is the clock. A
  // stale answer (an earlier seq, e.g. after a timeout) is counted and skipped: keep waiting for
  // the answer to this command, so one late frame cannot shift every later one
  const int64_t deadline = wake + static_cast<int64_t>(cfg_.lockstep_timeout * 1e9);
  skater_can::Frame frame;
  while (!in.have_sensor && !stop_.load(std::memory_order_relaxed))
  {
    const int64_t left = deadline - monotonicNs();
    if (left <= 0)
      break;
    const skater_can::ReceiveResult rr = bus_->receive(frame, std::chrono::nanoseconds(left));
    if (rr.status == ReceiveStatus::kTimeout)
      break;
    if (rr.status == ReceiveStatus::kFrame)
      processFrame(frame, in);
    else if (!noteBusEvent(rr, bus_off))
      break;
  }
  receiveQueued(in, bus_off, 8, false);  // anything else already queued (heartbeats), without waiting
}

void RtLoop::endLinkCycle(CycleInput& in, std::chrono::nanoseconds now)
{
  link_.endCycle(now);
  const uint16_t lf = link_.faults();
  in.box_fault = (lf & skater_can::link_fault::kBoxFault) != 0;
  in.link_faults = linkFaultsToDriver(lf);
  counters_.bus_off.store(in.bus_off, std::memory_order_relaxed);
  const auto& lc = link_.counters();
  counters_.foreign_commands.store(lc.foreign_commands, std::memory_order_relaxed);
  counters_.box_resets.store(lc.box_resets, std::memory_order_relaxed);
  counters_.encoder_jumps.store(lc.encoder_jumps, std::memory_order_relaxed);
  counters_.box_version.store(link_.boxVersion(), std::memory_order_relaxed);
  counters_.encoder_rehomed.store(link_.encoderRehomed(), std::memory_order_relaxed);
}

void RtLoop::send(skater_can::Frame& frame, CycleRecord& rec)
{
  skater_can::CommandFrame sent;
  skater_can::decode(frame, sent);
  rec.seq_sent = sent.seq;
  if (!sent.enable)
    rec.dac = { { 0, 0 } };  // the link withholds Enable (comm not up, version, box reset)
  // the candump log's transmit stamp: when it was sent (CLOCK_REALTIME, like the kernel's receive
  // stamps)
  timespec rt;
  clock_gettime(CLOCK_REALTIME, &rt);
  frame.timestamp = std::chrono::nanoseconds(int64_t(rt.tv_sec) * 1000000000LL + rt.tv_nsec);
  if (!bus_->send(frame))
    counters_.send_failures.fetch_add(1, std::memory_order_relaxed);
  pushFrame(frame, true);
}

void RtLoop::settleStep(uint64_t done_cycles, const CycleRecord& rec)
{
  if (!settle_active_.load(std::memory_order_acquire) || done_cycles <= settle_from_ ||
      (done_cycles - settle_from_) % settle_step_ != 0)
    return;
  // the end of a settle step: the rule of DriverAdvance's still_velocity on this cycle's state
  settle_waited_ += settle_step_s_;
  settle_quiet_ = std::abs(rec.psi3_dot) < settle_velocity_ ? settle_quiet_ + settle_step_s_ : 0.0;
  const bool still = settle_quiet_ >= settle_time_ - 1e-9;
  if (still || !(settle_waited_ <= settle_max_s_))
  {
    settle_still_.store(still, std::memory_order_relaxed);
    settle_active_.store(false, std::memory_order_release);
  }
  else
  {
    granted_.store(done_cycles + settle_step_, std::memory_order_release);
  }
}

std::string kernelPreemption(const std::string& uname_version, const std::string& cmdline, const std::string& debugfs,
                             const std::string& config)
{
  const auto has = [](const std::string& s, const std::string& w) { return s.find(w) != std::string::npos; };
  if (has(uname_version, "PREEMPT_RT") || has(config, "CONFIG_PREEMPT_RT=y"))
    return "rt";
  const auto word = [](const std::string& s, std::size_t from) {
    std::size_t e = from;
    while (e < s.size() && std::isalpha(static_cast<unsigned char>(s[e])))
      ++e;
    return s.substr(from, e - from);
  };
  const std::size_t open = debugfs.find('(');
  if (open != std::string::npos)
    return word(debugfs, open + 1);  // the active model of a dynamic kernel, as it is now
  const std::size_t arg = cmdline.find("preempt=");
  if (arg != std::string::npos && (arg == 0 || cmdline[arg - 1] == ' '))
    return word(cmdline, arg + 8);
  if (has(config, "CONFIG_PREEMPT_NONE=y"))
    return "none";
  if (has(config, "CONFIG_PREEMPT_VOLUNTARY=y"))
    return "voluntary";
  if (has(config, "CONFIG_PREEMPT_LAZY=y"))
    return "lazy";
  if (has(config, "CONFIG_PREEMPT=y"))
    return "full";
  if (has(uname_version, "PREEMPT_DYNAMIC"))
    return "";  // a dynamic kernel whose build default this process cannot read
  if (has(uname_version, " PREEMPT "))
    return "full";
  return "";
}

std::string readKernelPreemption()
{
  const auto slurp = [](const char* path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  utsname u{};
  const std::string version = uname(&u) == 0 ? u.version : "";
  std::string config;
  if (gzFile z = gzopen("/proc/config.gz", "rb"))
  {
    char buf[16384];
    int n;
    while ((n = gzread(z, buf, sizeof buf)) > 0)
      config.append(buf, static_cast<std::size_t>(n));
    gzclose(z);
  }
  return kernelPreemption(version + " ", slurp("/proc/cmdline"), slurp("/sys/kernel/debug/sched/preempt"), config);
}

}  // namespace skater_driver
