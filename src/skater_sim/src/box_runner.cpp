// BoxRunner: the box's loop thread on a bus (box_runner.h).
#include "skater_sim/box_runner.h"

#include <sched.h>
#include <sys/mman.h>

#include <chrono>
#include <cstring>

namespace skater_sim
{
namespace sc = skater_can;
using Clock = std::chrono::steady_clock;

BoxRunner::BoxRunner(Box& box, sc::Bus& bus, uint64_t ground_truth_every)
  : box_(box), bus_(bus), gt_every_(ground_truth_every ? ground_truth_every : 1)
{
  physics_now_ = box.physics().dynamics().config();
}

BoxRunner::~BoxRunner()
{
  stop();
}

void BoxRunner::start(bool realtime_priority)
{
  if (running_)
    return;
  stop_ = false;
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  if (realtime_priority)
  {
    sched_param sp{};
    sp.sched_priority = 80;
    if (pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp) != 0)
      warning_ += "SCHED_FIFO refused (running at normal priority); ";
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      warning_ += std::string("mlockall refused: ") + std::strerror(errno) + "; ";
  }
}

void BoxRunner::stop()
{
  stop_ = true;
  if (thread_.joinable())
    thread_.join();
  running_ = false;
}

std::string BoxRunner::warning() const
{
  return warning_;
}

void BoxRunner::requestStateReset(const Vec3& q, const Vec3& qd)
{
  std::lock_guard<std::mutex> l(req_mutex_);
  req_reset_ = std::make_pair(q, qd);
  pending_ = true;
}

void BoxRunner::requestPhysics(const PhysicsConfig& cfg)
{
  cfg.validate();
  std::lock_guard<std::mutex> l(req_mutex_);
  req_physics_ = cfg;
  physics_now_ = cfg;
  pending_ = true;
}

PhysicsConfig BoxRunner::physicsConfig() const
{
  std::lock_guard<std::mutex> l(req_mutex_);
  return physics_now_;
}

void BoxRunner::requestFaults(const FaultSettings& f)
{
  f.validate();
  std::lock_guard<std::mutex> l(req_mutex_);
  req_faults_ = f;
  pending_ = true;
}

void BoxRunner::requestEncoderGlitch(int64_t counts)
{
  std::lock_guard<std::mutex> l(req_mutex_);
  req_glitch_ += counts;
  pending_ = true;
}

void BoxRunner::requestBoxReset()
{
  std::lock_guard<std::mutex> l(req_mutex_);
  req_box_reset_ = true;
  pending_ = true;
}

void BoxRunner::requestEstopButton()
{
  std::lock_guard<std::mutex> l(req_mutex_);
  req_estop_ = true;
  pending_ = true;
}

bool BoxRunner::takeGroundTruth(GroundTruth& out)
{
  std::lock_guard<std::mutex> l(gt_mutex_);
  if (!gt_fresh_)
    return false;
  out = gt_;
  gt_fresh_ = false;
  return true;
}

void BoxRunner::onFrame(const sc::Frame& in)
{
  applyRequests(true);
  box_.handleFrame(in, driven_out_);
  flush(driven_out_);
  publish();
}

void BoxRunner::applyRequests(bool block)
{
  if (!pending_.load(std::memory_order_acquire))
    return;
  std::unique_lock<std::mutex> l(req_mutex_, std::defer_lock);
  if (block)
    l.lock();
  else if (!l.try_lock())
    return;  // a ROS thread is writing: next cycle
  if (req_physics_)
  {
    box_.physics().setConfig(*req_physics_);  // validated by requestPhysics
    req_physics_.reset();
  }
  if (req_reset_)
  {
    box_.physics().reset(req_reset_->first, req_reset_->second);
    req_reset_.reset();
  }
  if (req_faults_)
  {
    box_.setFaults(*req_faults_);
    req_faults_.reset();
  }
  if (req_glitch_ != 0)
  {
    box_.encoderGlitch(req_glitch_);
    req_glitch_ = 0;
  }
  if (req_box_reset_)
  {
    box_.resetBox();
    req_box_reset_ = false;
  }
  if (req_estop_)
  {
    box_.pressEstopButton();
    req_estop_ = false;
  }
  pending_ = false;
}

void BoxRunner::flush(Outbox& out)
{
  for (int i = 0; i < out.count; ++i)
  {
    if (bus_.send(out.frames[i]))
      ++sent_;
    else
      ++send_failures_;
  }
  out.clear();
}

void BoxRunner::publish()
{
  const uint64_t c = box_.cycles();
  if (c - last_gt_cycle_ < gt_every_ && last_gt_cycle_ != 0)
    return;
  last_gt_cycle_ = c == 0 ? 1 : c;
  const GroundTruth g = box_.groundTruth();
  // every sample into the ring (single producer: this thread)
  const size_t h = ring_head_.load(std::memory_order_relaxed);
  const size_t n = (h + 1) % kGroundTruthRing;
  if (n == ring_tail_.load(std::memory_order_acquire))
    ring_lost_.fetch_add(1, std::memory_order_relaxed);  // full: the consumer is far behind
  else
  {
    ring_[h] = g;
    ring_head_.store(n, std::memory_order_release);
  }
  std::unique_lock<std::mutex> l(gt_mutex_, std::try_to_lock);
  if (!l.owns_lock())
    return;
  gt_ = g;
  gt_fresh_ = true;
}

size_t BoxRunner::takeGroundTruthSamples(std::vector<GroundTruth>& out)
{
  size_t k = 0;
  size_t t = ring_tail_.load(std::memory_order_relaxed);
  while (t != ring_head_.load(std::memory_order_acquire))
  {
    out.push_back(ring_[t]);
    t = (t + 1) % kGroundTruthRing;
    ring_tail_.store(t, std::memory_order_release);
    ++k;
  }
  return k;
}

void BoxRunner::loop()
{
  Outbox out;
  sc::Frame in;
  const bool lockstep = box_.config().lockstep;
  const auto period = std::chrono::microseconds(sc::kCommandPeriodUs);
  auto next = Clock::now() + period;
  while (!stop_.load(std::memory_order_relaxed))
  {
    std::chrono::nanoseconds timeout = std::chrono::milliseconds(20);
    if (!lockstep)
    {
      const auto now = Clock::now();
      timeout =
          next > now ? std::chrono::duration_cast<std::chrono::nanoseconds>(next - now) : std::chrono::nanoseconds(0);
    }
    const sc::ReceiveResult r = bus_.receive(in, timeout);
    if (r.ok())
    {
      box_.handleFrame(in, out);
      flush(out);
      if (lockstep)
      {
        applyRequests();
        publish();
      }
    }
    else if (lockstep)
    {
      applyRequests();
      publish();
    }
    if (!lockstep && Clock::now() >= next)
    {
      applyRequests();
      box_.cycle(out);
      flush(out);
      publish();
      next += period;
      if (Clock::now() > next + 50 * period)
        next = Clock::now() + period;  // fell far behind (debugger, suspend): do not race to catch up
    }
  }
}

}  // namespace skater_sim
