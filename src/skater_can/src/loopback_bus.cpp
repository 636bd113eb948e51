// LoopbackHub/LoopbackBus (in-process CAN medium) and ScriptedBus (DummyBus-style fake).
#include "skater_can/loopback_bus.h"

#include <algorithm>
#include <stdexcept>
#include <map>

namespace skater_can
{
namespace
{
template <typename Queue>
bool waitFor(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, Queue& q,
             std::chrono::nanoseconds timeout)
{
  if (timeout.count() <= 0)
    return !q.empty();
  return cv.wait_for(lock, timeout, [&] { return !q.empty(); });
}
}  // namespace

std::shared_ptr<LoopbackHub> LoopbackHub::named(const std::string& name)
{
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<LoopbackHub>> registry;
  std::lock_guard<std::mutex> lock(registry_mutex);
  std::shared_ptr<LoopbackHub> hub = registry[name].lock();
  if (!hub)
  {
    hub = std::make_shared<LoopbackHub>();
    registry[name] = hub;
  }
  return hub;
}

std::unique_ptr<LoopbackBus> LoopbackHub::connect(const BusOptions& options, const std::string& description)
{
  std::unique_ptr<LoopbackBus> bus(new LoopbackBus(shared_from_this(), options, description));
  attach(bus.get());
  return bus;
}

std::unique_ptr<LoopbackBus> LoopbackHub::connectSynchronous(Handler handler, const BusOptions& options,
                                                             const std::string& description)
{
  if (!handler)
    throw std::invalid_argument("LoopbackHub::connectSynchronous: empty handler");
  std::unique_ptr<LoopbackBus> bus(new LoopbackBus(shared_from_this(), options, description));
  bus->handler_ = std::move(handler);  // before it is attached: no frame can miss the handler
  attach(bus.get());
  return bus;
}

void LoopbackHub::attach(LoopbackBus* bus)
{
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    buses_.push_back(bus);
  }
  changed_.notify_all();
}

size_t LoopbackHub::endpoints() const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return buses_.size();
}

bool LoopbackHub::waitForEndpoints(size_t n, std::chrono::nanoseconds timeout) const
{
  std::unique_lock<std::recursive_mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return buses_.size() >= n; });
}

void LoopbackHub::deliver(const LoopbackBus* from, const Frame& frame)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  // by index: a handler's own sends re-enter here (same thread) but never attach or detach
  for (size_t i = 0; i < buses_.size(); ++i)
    if (buses_[i] != from)
      buses_[i]->push(frame);
}

void LoopbackHub::detach(const LoopbackBus* bus)
{
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    buses_.erase(std::remove(buses_.begin(), buses_.end(), bus), buses_.end());
  }
  changed_.notify_all();
}

LoopbackBus::LoopbackBus(std::shared_ptr<LoopbackHub> hub, const BusOptions& options, std::string description)
  : hub_(std::move(hub)), options_(options), description_(std::move(description))
{
}

LoopbackBus::~LoopbackBus()
{
  hub_->detach(this);
}

bool LoopbackBus::send(const Frame& frame)
{
  if (frame.dlc > kMaxDlc)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.tx_errors;
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.tx_frames;
  }
  hub_->deliver(this, frame);
  return true;
}

void LoopbackBus::push(const Frame& frame)
{
  if (frame.isError() ? !options_.error_frames : !passesFilter(options_.rx_ids, frame.id))
    return;
  Frame copy = frame;
  copy.timestamp = realtimeNow();
  if (handler_)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.rx_frames;
    }
    handler_(copy);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(copy);
  }
  cv_.notify_one();
}

ReceiveResult LoopbackBus::receive(Frame& frame, std::chrono::nanoseconds timeout)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (!waitFor(lock, cv_, queue_, timeout))
    return ReceiveResult{};
  frame = queue_.front();
  queue_.pop_front();
  if (frame.isError())
  {
    ++stats_.error_frames;
    return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kBusError, 0 };
  }
  ++stats_.rx_frames;
  return ReceiveResult{ ReceiveStatus::kFrame, BusEvent::kNone, 0 };
}

BusStats LoopbackBus::stats() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

// ---------------------------------------------------------------- ScriptedBus

ScriptedBus::ScriptedBus(std::string description) : description_(std::move(description))
{
}

void ScriptedBus::expect(const Frame& request, const std::vector<Frame>& replies)
{
  std::lock_guard<std::mutex> lock(mutex_);
  expectations_.push_back(Expectation{ request, replies });
}

void ScriptedBus::setResponder(Responder responder)
{
  std::lock_guard<std::mutex> lock(mutex_);
  responder_ = std::move(responder);
}

void ScriptedBus::inject(const Frame& frame)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Item item{ frame, BusEvent::kNone };
    item.frame.timestamp = realtimeNow();
    rx_.push_back(item);
  }
  cv_.notify_one();
}

void ScriptedBus::injectEvent(BusEvent event)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Item item;
    item.frame.id = kErrFlag;
    item.frame.dlc = kMaxDlc;
    item.frame.timestamp = realtimeNow();
    item.event = event;
    rx_.push_back(item);
  }
  cv_.notify_one();
}

void ScriptedBus::failSends(unsigned count)
{
  std::lock_guard<std::mutex> lock(mutex_);
  fail_sends_ = count;
}

std::vector<Frame> ScriptedBus::sent() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return sent_;
}

std::vector<Frame> ScriptedBus::unexpected() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return unexpected_;
}

size_t ScriptedBus::pendingExpectations() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return expectations_.size();
}

bool ScriptedBus::verify() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return expectations_.empty() && unexpected_.empty();
}

bool ScriptedBus::send(const Frame& frame)
{
  std::vector<Frame> replies;
  Responder responder;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fail_sends_ > 0)
    {
      --fail_sends_;
      ++stats_.tx_enobufs;
      last_error_ = "send: No buffer space available (scripted)";
      return false;
    }
    ++stats_.tx_frames;
    sent_.push_back(frame);
    if (!expectations_.empty() && expectations_.front().request == frame)
    {
      replies = expectations_.front().replies;
      expectations_.pop_front();
    }
    else
    {
      unexpected_.push_back(frame);
      responder = responder_;
    }
  }
  if (responder)
    replies = responder(frame);
  for (const Frame& r : replies)
    inject(r);
  return true;
}

ReceiveResult ScriptedBus::receive(Frame& frame, std::chrono::nanoseconds timeout)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (!waitFor(lock, cv_, rx_, timeout))
    return ReceiveResult{};
  const Item item = rx_.front();
  rx_.pop_front();
  frame = item.frame;
  if (item.event != BusEvent::kNone || frame.isError())
  {
    ++stats_.error_frames;
    if (item.event == BusEvent::kBusOff)
    {
      ++stats_.bus_off;
      stats_.is_bus_off = true;
    }
    if (item.event == BusEvent::kRestarted)
    {
      ++stats_.restarts;
      stats_.is_bus_off = false;
    }
    return ReceiveResult{ ReceiveStatus::kBusEvent, item.event == BusEvent::kNone ? BusEvent::kBusError : item.event,
                          0 };
  }
  ++stats_.rx_frames;
  return ReceiveResult{ ReceiveStatus::kFrame, BusEvent::kNone, 0 };
}

BusStats ScriptedBus::stats() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::string ScriptedBus::lastError() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

}  // namespace skater_can
