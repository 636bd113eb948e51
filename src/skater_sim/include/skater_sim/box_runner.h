// Puts a Box on a skater_can::Bus in its own thread: lockstep (each command frame advances one
// 400 us cycle; as fast as the driver sends) or real time (cycles paced by the wall clock with
// blocking receives up to each deadline). Control requests from other threads (reset, physics
// options, faults) are handed over through a mutex the loop only try-locks; ground truth comes
// back the same way, decimated. The loop does not allocate or log.
#pragma once

#include "skater_sim/box.h"

#include <skater_can/bus.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace skater_sim
{
class BoxRunner
{
public:
  /// box and bus must outlive the runner. ground_truth_every: publish a snapshot every n cycles.
  BoxRunner(Box& box, skater_can::Bus& bus, uint64_t ground_truth_every = 50);
  ~BoxRunner();
  BoxRunner(const BoxRunner&) = delete;
  BoxRunner& operator=(const BoxRunner&) = delete;

  /// Starts the loop thread. realtime_priority: try SCHED_FIFO + mlockall (warning() on refusal).
  void start(bool realtime_priority = false);
  /// Stops and joins the loop thread.
  void stop();
  /// Lockstep without a thread (the in-process rig: skater_can::LoopbackHub::connectSynchronous
  /// calls it inside the driver's send): the requests pending since the last frame take effect,
  /// then `in` is handled (a Command = one cycle) and the answer sent on the bus before this
  /// returns. Pending requests are waited for, never deferred, so a request made while the
  /// gated clock stands still acts at the next cycle, every run. Not with start().
  void onFrame(const skater_can::Frame& in);
  bool running() const
  {
    return running_;
  }
  /// One-time warning from start() (e.g. SCHED_FIFO refused); empty if none.
  std::string warning() const;

  /// Thread-safe requests, applied by the loop between cycles.
  void requestStateReset(const Vec3& q, const Vec3& qd);
  /// @throw std::invalid_argument if cfg is invalid (nothing is changed then).
  void requestPhysics(const PhysicsConfig& cfg);
  /// @throw std::invalid_argument if f is invalid.
  void requestFaults(const FaultSettings& f);
  void requestEncoderGlitch(int64_t counts);
  void requestBoxReset();
  void requestEstopButton();
  /// The physics options in force (copy, thread-safe).
  PhysicsConfig physicsConfig() const;

  /// Latest decimated ground truth; false if none since the last call.
  bool takeGroundTruth(GroundTruth& out);
  /// Every decimated ground-truth sample since the last call, oldest first (a lock-free ring of
  /// kGroundTruthRing; a consumer that falls that far behind loses the oldest, counted).
  /// One consumer thread. @return how many were appended to `out`.
  size_t takeGroundTruthSamples(std::vector<GroundTruth>& out);
  uint64_t groundTruthLost() const
  {
    return ring_lost_;
  }
  static constexpr size_t kGroundTruthRing = 4096;
  /// Frames sent / bus send failures so far.
  uint64_t framesSent() const
  {
    return sent_;
  }
  uint64_t sendFailures() const
  {
    return send_failures_;
  }

private:
  void loop();
  /// block: wait for a ROS thread writing a request (lockstep on the caller's thread) instead
  /// of trying again next cycle (the box's own loop thread).
  void applyRequests(bool block = false);
  void flush(Outbox& out);
  void publish();

  Box& box_;
  skater_can::Bus& bus_;
  uint64_t gt_every_;
  std::thread thread_;
  std::atomic<bool> running_{ false };
  std::atomic<bool> stop_{ false };
  std::atomic<uint64_t> sent_{ 0 }, send_failures_{ 0 };
  std::string warning_;
  Outbox driven_out_;  ///< onFrame's answer

  mutable std::mutex req_mutex_;
  std::atomic<bool> pending_{ false };
  std::optional<std::pair<Vec3, Vec3>> req_reset_;
  std::optional<PhysicsConfig> req_physics_;
  std::optional<FaultSettings> req_faults_;
  int64_t req_glitch_ = 0;
  bool req_box_reset_ = false;
  bool req_estop_ = false;
  PhysicsConfig physics_now_;

  std::array<GroundTruth, kGroundTruthRing> ring_{};
  std::atomic<size_t> ring_head_{ 0 }, ring_tail_{ 0 };
  std::atomic<uint64_t> ring_lost_{ 0 };
  mutable std::mutex gt_mutex_;
  GroundTruth gt_;
  bool gt_fresh_ = false;
  uint64_t last_gt_cycle_ = 0;
};

}  // namespace skater_sim
