// The real-time loop thread: paces the controller at 2500 Hz with clock_nanosleep(TIMER_ABSTIME)
// on CLOCK_MONOTONIC (real-time mode) or by the box's answer (lockstep mode against the
// simulator), talks to the box through a skater_can::Bus, and hands data to and from the ROS
// threads through lock-free SPSC queues only. SCHED_FIFO and mlockall are requested; a refusal
// gives one warning (warnings()) and a flag (rtGranted(), memoryLocked()), and the loop carries on.
// Inside the loop: no allocation, no logging, no lock shared with another thread.
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/spsc_queue.h"
#include "skater_driver/timing_stats.h"

#include <skater_can/box_protocol.h>
#include <skater_can/bus.h>
#include <skater_can/frame.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace skater_driver
{
struct LoopConfig
{
  bool lockstep = false;                       ///< paced by the box's answer instead of the clock
  double period = skater_can::kCommandPeriod;  ///< [s]
  bool sched_fifo = true;                      ///< request SCHED_FIFO
  int priority = 80;                           ///< SCHED_FIFO priority
  int cpu = -1;                                ///< pin to this CPU (-1: no affinity)
  bool lock_memory = true;                     ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  double lockstep_timeout =
      0.5;  ///< [s] wait for the box's answer in lockstep mode (virtual time: a wall-clock stall of the machine is not a lost frame)
  double spin_us = 0.0;              ///< sleep to deadline - spin_us, then busy-wait (0 = off)
  std::size_t record_queue = 16384;  ///< cycles buffered toward the ROS side
  /// Lockstep only: the clock is gated (doc/driver.md "Deterministic lockstep"). Simulated time
  /// advances only while the controller is busy() (move, script, calibration, fault clearing),
  /// for one cycle per request handed in, and for the cycles granted by grant(); otherwise it
  /// stands still, whatever the other nodes do and however long they take.
  bool gated = false;
  /// The driver side of doc/protocol.md (heartbeat timeout, encoder plausibility, ...).
  skater_can::DriverLinkConfig link;
  /// [s] real time: the start-up scheduling check measures the wake-up latency of this much of
  /// the first cycles (schedulingReport()); 0: no check
  double startup_check = 1.0;
};

/// What the start-up scheduling check judges (real time): the scheduling the loop got and the
/// wake-up latencies of its first cycles.
struct SchedulingInput
{
  bool lockstep = false;                       ///< paced by the box's answers: nothing to check
  bool fifo_requested = true;                  ///< LoopConfig::sched_fifo
  bool fifo_granted = false;                   ///< RtLoop::rtGranted()
  int priority = 80;                           ///< LoopConfig::priority
  bool memory_locked = true;                   ///< RtLoop::memoryLocked() (or not requested)
  int cpu = -1;                                ///< LoopConfig::cpu (-1: no affinity)
  double period = skater_can::kCommandPeriod;  ///< [s]
  /// safety/max_missed_frames: the consecutive cycles without a command the box's watchdog (and
  /// the driver's missed-frame rule) tolerates; a wake-up later than this many periods faults
  int max_missed_frames = 5;
  std::vector<int64_t> wake_latency_ns;  ///< wake-up - deadline of each of the first cycles
  /// The kernel's preemption model (kernelPreemption): "none" and "voluntary" finish their own
  /// work before waking the loop (stalls of milliseconds however the loop is scheduled)
  std::string kernel_preemption;
};

/// The kernel's preemption model from what the system shows: "rt" (PREEMPT_RT), "full", "lazy",
/// "voluntary", "none", or "" when it cannot be told. uname_version: uname -v; cmdline:
/// /proc/cmdline (preempt=...); debugfs: /sys/kernel/debug/sched/preempt ("none (voluntary) full",
/// the active one in parentheses); config: the kernel's .config (/proc/config.gz, decompressed),
/// for a PREEMPT_DYNAMIC kernel's build default. Any of them may be empty.
std::string kernelPreemption(const std::string& uname_version, const std::string& cmdline, const std::string& debugfs,
                             const std::string& config);
/// kernelPreemption of this machine (reads uname, /proc/cmdline, debugfs if mounted, /proc/config.gz).
std::string readKernelPreemption();

/// The verdict of the start-up scheduling check.
struct SchedulingReport
{
  bool ready = false;  ///< measured (real time: once the first startup_check seconds have run; or the check is off)
  bool ok = true;      ///< the scheduling can hold the loop's rate without faulting
  std::size_t cycles = 0;
  double p99_us = 0.0, max_us = 0.0, late_pct = 0.0;  ///< of the first cycles' wake-ups
  double tolerated_us = 0.0;                          ///< max_missed_frames x period
  /// One line: the figures and, when !ok, what is wrong and the settings that fix it.
  std::string text;
};

/// The start-up scheduling check's rule (doc/driver.md "Start-up scheduling check"): not ok when
/// SCHED_FIFO was requested and refused (or not requested), or when the p99 or the maximum of the
/// first cycles' wake-up latencies reaches max_missed_frames x period (a wake-up that late trips
/// the box's watchdog: box_fault, missing_frames). Pure: no clock, no ROS.
SchedulingReport assessScheduling(const SchedulingInput& in);

/// The driver's fault:: bits for skater_can::link_fault bits (the missed-sensor rule is the
/// SafetyMonitor's own, counted per cycle; the box's latched fault is fault::kBoxFault).
uint32_t linkFaultsToDriver(uint16_t link_faults);

/// A raw frame as seen by the loop (for the candump log).
struct RawFrame
{
  skater_can::Frame frame;
  bool tx = false;
  uint64_t cycle = 0;
};

/// Counters of the loop (relaxed atomics; read from any thread).
struct LoopCounters
{
  std::atomic<uint64_t> sensor_frames{ 0 };
  std::atomic<uint64_t> decode_errors{ 0 };
  std::atomic<uint64_t> stale_frames{ 0 };  ///< sensor frames answering an older command
  std::atomic<uint64_t> send_failures{ 0 };
  std::atomic<uint64_t> bus_events{ 0 };
  std::atomic<uint64_t> records_dropped{ 0 };  ///< record queue full (the ROS side is behind)
  std::atomic<uint64_t> frames_dropped{ 0 };
  std::atomic<uint64_t> heartbeats{ 0 };
  std::atomic<uint16_t> box_fault_flags{ 0 };
  std::atomic<uint8_t> box_state{ 0 };
  std::atomic<bool> bus_off{ false };
  std::atomic<uint64_t> foreign_commands{ 0 };  ///< Commands on the bus from another sender
  std::atomic<uint64_t> box_resets{ 0 };        ///< box power cycles seen
  std::atomic<uint64_t> encoder_jumps{ 0 };     ///< implausible encoder steps (re-homed)
  std::atomic<uint64_t> emergencies{ 0 };
  std::atomic<uint8_t> box_version{ skater_can::kProtocolVersion };  ///< from the last heartbeat
  std::atomic<int64_t> encoder_rehomed{ 0 };                         ///< counts removed by re-homing
};

class RtLoop
{
public:
  /// Takes ownership of the bus. The controller must outlive the loop.
  RtLoop(Controller& controller, std::unique_ptr<skater_can::Bus> bus, const LoopConfig& cfg);
  ~RtLoop();
  RtLoop(const RtLoop&) = delete;
  RtLoop& operator=(const RtLoop&) = delete;

  /// Start the thread (allocations done before). @throw std::runtime_error if it cannot start.
  void start();
  /// Stop and join (idempotent). The last command sent has enable = false.
  void stop();
  bool running() const
  {
    return running_.load();
  }

  /// Any thread: queue a request (producers are serialised by an internal mutex that the RT
  /// thread never takes). @return false if the queue is full.
  bool request(const Request& r);
  /// Any thread: next event from the loop (consumers serialised likewise).
  bool popEvent(Event& e);
  /// One consumer thread: the per-cycle records and raw frames.
  bool popRecord(CycleRecord& r)
  {
    return records_.pop(r);
  }
  bool popFrame(RawFrame& f)
  {
    return frames_.pop(f);
  }

  /// Loop time [s] now: CLOCK_MONOTONIC since start (real time) or cycles x period (lockstep).
  double now() const;
  /// Gated lockstep: let the clock run `cycles` more cycles (counted from now, or from the end of
  /// an earlier grant still running). @return the cycle count at which this grant ends.
  uint64_t grant(uint64_t cycles);
  /// Gated lockstep: let the clock run in steps of `step` cycles (step_s seconds each) and stop
  /// after the first step whose end finds |psi3_dot| below `still_velocity` for the last
  /// `still_time` seconds of steps, or once more than `max_s` seconds of steps have run: the
  /// experiment's settle rule, evaluated by the loop itself at the steps' last cycles (no round
  /// trip per step). Done when settling() is false and the clock stands still again; then
  /// settledStill() says which way it ended.
  void grantUntilStill(uint64_t step, double step_s, double max_s, double still_velocity, double still_time);
  bool settling() const
  {
    return settle_active_.load(std::memory_order_acquire);
  }
  bool settledStill() const
  {
    return settle_still_.load(std::memory_order_acquire);
  }
  /// True once the loop has run to `cycle` and the clock stands still again (or is not gated).
  bool reached(uint64_t cycle) const
  {
    return cycle_.load() >= cycle && (!cfg_.gated || idle_.load());
  }
  /// Gated lockstep: the clock stands still (nothing to do, no grant left).
  bool idle() const
  {
    return idle_.load();
  }
  /// Gated lockstep, while idle(): the record of the last cycle before the clock stood still
  /// (written once per stop, not per cycle). False if the clock has not stopped yet.
  bool stoppedRecord(CycleRecord& out) const;
  const TimingStats& timing() const
  {
    return timing_;
  }
  void clearTiming()
  {
    timing_.clear();
  }
  const LoopCounters& counters() const
  {
    return counters_;
  }
  bool rtGranted() const
  {
    return rt_granted_.load();
  }
  bool memoryLocked() const
  {
    return mem_locked_.load();
  }
  /// One-time warnings (SCHED_FIFO / mlockall refused); set before the loop's first cycle.
  std::string warnings() const;
  /// The start-up scheduling check (assessScheduling on the first LoopConfig::startup_check
  /// seconds of wake-ups): ready = false until they have run (ready and ok at once when startup_check
  /// is 0: "off"); lockstep: ready and ok at once.
  /// Any thread (allocates; the loop only stores the samples).
  SchedulingReport schedulingReport() const;
  uint64_t cycles() const
  {
    return cycle_.load();
  }
  /// CPU time consumed by the loop thread so far [s] (0 if not started).
  double threadCpuSeconds() const;
  const std::string& busDescription() const
  {
    return bus_desc_;
  }
  const LoopConfig& config() const
  {
    return cfg_;
  }
  skater_can::BusStats busStats() const
  {
    return bus_->stats();
  }

private:
  /// Real-time pacing state (the loop thread's).
  struct Pacing
  {
    int64_t period_ns = 0, spin_ns = 0;
    int64_t next = 0;  ///< the next deadline [ns, CLOCK_MONOTONIC]
    int64_t last_wake = 0;
  };
  void run();
  /// Real time: sleep to the deadline (skipping missed ones, counted); @return the wake time.
  int64_t waitDeadline(Pacing& p, int64_t& late_ns);
  /// Up to `max` frames already received, without waiting (bus events noted if note_events).
  void receiveQueued(CycleInput& in, bool& bus_off, int max, bool note_events);
  /// Gated lockstep: stand still (publishing `last` once) until there is work; false if stopping.
  bool waitForWork(const CycleRecord& last);
  /// Lockstep: the answer to the last command (up to lockstep_timeout after `wake`), then anything queued.
  void waitAnswer(int64_t wake, CycleInput& in, bool& bus_off);
  /// The link's end-of-cycle rules into `in` and the counters.
  void endLinkCycle(CycleInput& in, std::chrono::nanoseconds now);
  /// Stamps, sends and logs the command frame; its seq (and a withheld Enable) into `rec`.
  void send(skater_can::Frame& frame, CycleRecord& rec);
  /// Gated lockstep: grantUntilStill's rule at the end of each of its steps.
  void settleStep(uint64_t done_cycles, const CycleRecord& rec);
  void setupThread();
  void processFrame(const skater_can::Frame& f, CycleInput& in);
  /// Counts a bus event and tracks bus-off; false when receiving should stop this cycle.
  bool noteBusEvent(const skater_can::ReceiveResult& rr, bool& bus_off);
  void pushFrame(const skater_can::Frame& f, bool tx);

  Controller& ctl_;
  std::unique_ptr<skater_can::Bus> bus_;
  LoopConfig cfg_;
  std::string bus_desc_;
  SpscQueue<Request> requests_;
  SpscQueue<Event> events_;
  SpscQueue<CycleRecord> records_;
  SpscQueue<RawFrame> frames_;
  std::mutex producer_mutex_, consumer_mutex_;  // ROS side only
  TimingStats timing_;
  LoopCounters counters_;
  std::atomic<bool> running_{ false };
  std::atomic<bool> stop_{ false };
  std::atomic<bool> rt_granted_{ false };
  std::atomic<bool> mem_locked_{ false };
  std::atomic<uint64_t> cycle_{ 0 };
  std::atomic<uint64_t> granted_{ 0 };  ///< gated lockstep: time may run up to this cycle
  std::atomic<bool> idle_{ false };     ///< gated lockstep: the loop waits for work
  std::mutex grant_mutex_;              // ROS side only (grant() callers)
  // grantUntilStill: set by the ROS side before settle_active_ (release), then the loop's alone
  std::atomic<bool> settle_active_{ false }, settle_still_{ false };
  uint64_t settle_from_ = 0, settle_step_ = 1;
  double settle_step_s_ = 0.0, settle_max_s_ = 0.0, settle_velocity_ = 0.0, settle_time_ = 0.0;
  double settle_waited_ = 0.0, settle_quiet_ = 0.0;  // loop thread only
  mutable LatestValue<CycleRecord> stopped_;         // written by the loop once per stop of the gated clock
  mutable std::mutex stopped_readers_;               // ROS side only (stoppedRecord callers)
  std::atomic<int64_t> t0_ns_{ 0 };
  mutable std::mutex warn_mutex_;
  std::string warnings_;
  std::thread thread_;
  skater_can::DriverLink link_;
  double now_s_ = 0.0;  // loop time of the current cycle [s] (RT thread only)
  // the start-up check's samples: sized before start, written by the loop, published by the count
  std::vector<int64_t> startup_latency_;
  std::atomic<std::size_t> startup_count_{ 0 };
  double cpu_seconds_at_stop_ = 0.0;
};

/// CLOCK_MONOTONIC in ns.
int64_t monotonicNs();

}  // namespace skater_driver
