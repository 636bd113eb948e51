// In-process buses for unit tests and single-process setups: LoopbackBus endpoints on a
// shared LoopbackHub (a frame sent by one endpoint is received by every other endpoint, like
// a CAN bus), and ScriptedBus, a scripted fake in the style of ros_canopen's DummyBus
// (expected frame in -> reply frames out).
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "skater_can/bus.h"

namespace skater_can
{
class LoopbackBus;

/// The shared medium of LoopbackBus endpoints. Thread-safe.
class LoopbackHub : public std::enable_shared_from_this<LoopbackHub>
{
public:
  /// The hub registered under `name` (created on first use); used by "loopback://NAME".
  static std::shared_ptr<LoopbackHub> named(const std::string& name);
  /// A new endpoint on this hub.
  std::unique_ptr<LoopbackBus> connect(const BusOptions& options = BusOptions(), const std::string& description = "loop"
                                                                                                                  "bac"
                                                                                                                  "k");
  /// Called with each frame delivered to a synchronous endpoint.
  using Handler = std::function<void(const Frame&)>;
  /// A new synchronous endpoint: every frame another endpoint sends (and that passes
  /// `options`' filter) is handed to `handler` at once, in the sender's thread, before the
  /// sender's send() returns; frames the handler sends from there are queued at the other
  /// endpoints as usual. So a simulated box answers a Command within the driver's send(), and
  /// a lockstep cycle costs no thread switch. The endpoint's own receive() never sees a frame.
  /// The handler is never called after the endpoint is destroyed (delivery holds the hub).
  std::unique_ptr<LoopbackBus> connectSynchronous(Handler handler, const BusOptions& options = BusOptions(),
                                                  const std::string& description = "loopback (synchronous)");
  /// Endpoints on the hub now.
  size_t endpoints() const;
  /// Waits up to `timeout` (wall clock) until the hub has at least `n` endpoints.
  bool waitForEndpoints(size_t n, std::chrono::nanoseconds timeout) const;

private:
  friend class LoopbackBus;
  void attach(LoopbackBus* bus);
  void deliver(const LoopbackBus* from, const Frame& frame);
  void detach(const LoopbackBus* bus);
  // recursive: a synchronous endpoint's handler sends (delivers) from inside a delivery
  mutable std::recursive_mutex mutex_;
  mutable std::condition_variable_any changed_;
  std::vector<LoopbackBus*> buses_;
};

/// One endpoint of a LoopbackHub. Unbounded queue; timestamps are CLOCK_REALTIME at delivery.
class LoopbackBus : public Bus
{
public:
  ~LoopbackBus() override;
  bool send(const Frame& frame) override;
  ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) override;
  BusStats stats() const override;
  std::string description() const override
  {
    return description_;
  }
  std::string lastError() const override
  {
    return std::string();
  }

private:
  friend class LoopbackHub;
  LoopbackBus(std::shared_ptr<LoopbackHub> hub, const BusOptions& options, std::string description);
  void push(const Frame& frame);
  std::shared_ptr<LoopbackHub> hub_;
  LoopbackHub::Handler handler_;  ///< set: a synchronous endpoint (LoopbackHub::connectSynchronous)
  BusOptions options_;
  std::string description_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Frame> queue_;
  BusStats stats_;
};

/// A scripted fake bus: expect(request, replies) queues an expectation; when the code under
/// test sends a frame equal to the next expected request, its replies become receivable.
/// Frames that match no expectation are recorded as unexpected (and answered by the
/// auto-responder if one is set). inject() makes a frame or event receivable directly;
/// failSends() makes the next sends fail as with ENOBUFS. Thread-safe.
class ScriptedBus : public Bus
{
public:
  using Responder = std::function<std::vector<Frame>(const Frame&)>;
  explicit ScriptedBus(std::string description = "scripted");

  /// When `request` is sent next (in order of expect() calls), deliver `replies`.
  void expect(const Frame& request, const std::vector<Frame>& replies = {});
  /// Answers every frame not matched by an expectation (e.g. a fake box).
  void setResponder(Responder responder);
  /// Makes `frame` receivable now.
  void inject(const Frame& frame);
  /// Makes a bus event receivable now (receive() returns kBusEvent with this event).
  void injectEvent(BusEvent event);
  /// The next `count` send() calls fail and count as tx_enobufs.
  void failSends(unsigned count);

  std::vector<Frame> sent() const;        ///< every frame sent, in order
  std::vector<Frame> unexpected() const;  ///< sent frames that matched no expectation
  size_t pendingExpectations() const;     ///< expectations not met yet
  /// True when every expectation was met and no unexpected frame was sent.
  bool verify() const;

  bool send(const Frame& frame) override;
  ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) override;
  BusStats stats() const override;
  std::string description() const override
  {
    return description_;
  }
  std::string lastError() const override;

private:
  struct Item
  {
    Frame frame;
    BusEvent event = BusEvent::kNone;
  };
  struct Expectation
  {
    Frame request;
    std::vector<Frame> replies;
  };
  std::string description_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> rx_;
  std::deque<Expectation> expectations_;
  std::vector<Frame> sent_;
  std::vector<Frame> unexpected_;
  Responder responder_;
  unsigned fail_sends_ = 0;
  BusStats stats_;
  std::string last_error_;
};

}  // namespace skater_can
