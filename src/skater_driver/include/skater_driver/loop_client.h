// The non-real-time side's conversation with the real-time loop (RtLoop): requests with fresh
// ids, the loop's answers waited for by id, and one event thread that drains the loop's events:
// Event::kRetired goes to the ScriptStore (the one place an in-use script is freed), every other
// event to a listener (a fault, a script's end) and to the replies the callers wait for. Also the
// gated clock's advance (DriverAdvance). ROS-free; every method but start()/stop() may be called
// from any number of threads at once.
#pragma once

#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"
#include "skater_driver/script_store.h"

#include <array>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace skater_driver
{
/// What a refusal code means, for a user.
const char* codeText(Event::Code c);
/// A refusal for a user: its code's text, the faults it names and, for a latched fault, what
/// each means and how to clear it (faultAdvice).
std::string refusalText(const Event& e);

/// The loop's answer to one request.
struct Reply
{
  enum Status : uint8_t
  {
    kAccepted,
    kRejected,   ///< event.code says why (event.faults: the latched faults or the causes)
    kQueueFull,  ///< the request never reached the loop
    kNoAnswer,   ///< none within the timeout (or the client stopped)
    kNoScript,   ///< runScript: nothing loaded
  };
  Status status = kNoAnswer;
  Event event;
  double timeout = 0.0;  ///< [s] waited
  bool ok() const
  {
    return status == kAccepted;
  }
  /// "ok", or why not ("a fault is latched (reset first): estop", "request queue full", ...).
  std::string text() const;
};

/// DriverAdvance's request: run the gated clock `seconds`, or (still_velocity > 0) in steps of
/// check_period until |psi3_dot| < still_velocity for still_time (at most `seconds`).
struct AdvanceRequest
{
  double seconds = 0.0, still_velocity = 0.0, check_period = 0.0, still_time = 0.0;
};
struct AdvanceResult
{
  bool success = false;
  std::string message;
  double start_time = 0.0;  ///< loop time where the clock stood before [s]
  double time = 0.0;        ///< ... and where it stands still again
  uint64_t cycle = 0;
  double psi3 = 0.0, psi3_dot = 0.0;
  std::array<double, 2> q{ { 0, 0 } };
  bool still = false;  ///< with still_velocity: ended still (not at the maximum)
};
/// "" if valid, else the field, its value and the allowed range. period: the loop's [s].
std::string checkAdvance(const AdvanceRequest& a, double period);

class LoopClient
{
public:
  using Listener = std::function<void(const Event&)>;

  /// Both must outlive the client; the store must outlive the loop's use of its scripts.
  LoopClient(RtLoop& loop, ScriptStore& store);
  ~LoopClient();
  LoopClient(const LoopClient&) = delete;
  LoopClient& operator=(const LoopClient&) = delete;

  /// Starts the event thread; `listener` is called on it for every event but kRetired.
  void start(Listener listener = Listener());
  /// Wakes every waiter (they give up) and joins the event thread. Idempotent.
  void stop();

  /// Queues r with a fresh id. @return the id, 0 if the queue is full.
  uint32_t submit(Request r);
  /// Waits for the event of type want1 or want2 for request id (at most timeout_s).
  bool waitReply(uint32_t id, Event& out, double timeout_s, Event::Type want1 = Event::kAccepted,
                 Event::Type want2 = Event::kRejected);
  /// submit + waitReply.
  Reply call(const Request& r, double timeout_s = 2.0);
  /// Runs the store's loaded script `delay_s` from now (loop time; never in the past, plus two
  /// cycles so that the request arrives first). The script is the store's until the loop retires
  /// it; one that never reached the loop is given back (loaded again). script_id: its id.
  Reply runScript(double delay_s, uint32_t& script_id, double timeout_s = 2.0);

  /// Gated lockstep: run the clock as `a` says, then wait until the recorder has every cycle up
  /// to where it stands still (so that save_data and the topics have them). At most
  /// wall_timeout_s of wall time.
  AdvanceResult advance(const AdvanceRequest& a, const Recorder& recorder, double wall_timeout_s = 600.0);

  RtLoop& loop()
  {
    return loop_;
  }

private:
  void eventThread();
  bool running() const
  {
    return running_.load();
  }

  RtLoop& loop_;
  ScriptStore& store_;
  Listener listener_;
  std::atomic<bool> running_{ false };
  std::atomic<uint32_t> next_id_{ 1 };
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Event> replies_;
  std::thread thread_;
};

}  // namespace skater_driver
