// The non-real-time side's conversation with the loop (loop_client.h).
#include "skater_driver/loop_client.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace skater_driver
{
namespace
{
std::string seconds(double s)
{
  char b[32];
  std::snprintf(b, sizeof b, "%g", s);
  return b;
}
}  // namespace

const char* codeText(Event::Code c)
{
  switch (c)
  {
    case Event::kOk:
      return "ok";
    case Event::kFaultLatched:
      return "a fault is latched (reset first)";
    case Event::kCausepresent:
      return "the fault's cause is still present";
    case Event::kStartMismatch:
      return "the script's start is farther than script/start_tolerance from the current reference";
    case Event::kBusy:
      return "busy (calibrating)";
    case Event::kBadTarget:
      return "target outside the joint limits minus script/position_margin, or bad duration";
    case Event::kNotCalibrated:
      return "no sensor data yet";
    case Event::kCalibrationFailed:
      return "a hard stop was not found within calibration/timeout";
    case Event::kScriptRunning:
      return "a script is running: abort (or disable) it first";
    case Event::kMoveTooFast:
      return "the move exceeds script/max_velocity or script/max_acceleration: make it longer";
  }
  return "?";
}

std::string refusalText(const Event& e)
{
  return std::string(codeText(e.code)) + (e.faults ? ": " + faultNames(e.faults) : "") +
         (e.code == Event::kFaultLatched ? ". " + faultAdvice(e.faults) : "");
}

std::string Reply::text() const
{
  switch (status)
  {
    case kAccepted:
      return "ok";
    case kRejected:
      return refusalText(event);
    case kQueueFull:
      return "request queue full";
    case kNoAnswer:
      return "no answer from the real-time loop within " + seconds(timeout) + " s";
    case kNoScript:
      return "no script loaded";
  }
  return "?";
}

std::string checkAdvance(const AdvanceRequest& a, double period)
{
  const double max_s = 1e9 * period;
  const auto bad = [](const char* name, double v, const std::string& range) {
    return std::string(name) + " = " + std::to_string(v) + " outside " + range;
  };
  if (!std::isfinite(a.seconds) || a.seconds < 0.0 || a.seconds > max_s)
    return bad("seconds", a.seconds, "[0, " + std::to_string(max_s) + "]");
  if (!std::isfinite(a.still_velocity) || a.still_velocity < 0.0)
    return bad("still_velocity", a.still_velocity, "[0, inf)");
  if (!(a.still_velocity > 0.0))
    return "";
  if (!(std::isfinite(a.check_period) && a.check_period >= period && a.check_period <= max_s))
    return bad("check_period", a.check_period,
               "[" + std::to_string(period) + ", " + std::to_string(max_s) + "] with still_velocity > 0");
  if (!(std::isfinite(a.still_time) && a.still_time >= 0.0))
    return bad("still_time", a.still_time, "[0, inf) with still_velocity > 0");
  return "";
}

LoopClient::LoopClient(RtLoop& loop, ScriptStore& store) : loop_(loop), store_(store)
{
}

LoopClient::~LoopClient()
{
  stop();
}

void LoopClient::start(Listener listener)
{
  if (running_.exchange(true))
    return;
  listener_ = std::move(listener);
  thread_ = std::thread(&LoopClient::eventThread, this);
}

void LoopClient::stop()
{
  {
    std::lock_guard<std::mutex> l(m_);
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable())
    thread_.join();
}

void LoopClient::eventThread()
{
  while (running())
  {
    Event e;
    bool any = false;
    while (loop_.popEvent(e))
    {
      if (e.type == Event::kRetired)
      {
        store_.retire(e.script);  // the loop is done with it
        continue;
      }
      any = true;
      if (listener_)
        listener_(e);
      std::lock_guard<std::mutex> l(m_);
      replies_.push_back(e);
      while (replies_.size() > 256)
        replies_.pop_front();
    }
    if (any)
      cv_.notify_all();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

uint32_t LoopClient::submit(Request r)
{
  r.id = next_id_.fetch_add(1);
  if (!loop_.request(r))
    return 0;
  return r.id;
}

bool LoopClient::waitReply(uint32_t id, Event& out, double timeout_s, Event::Type want1, Event::Type want2)
{
  std::unique_lock<std::mutex> l(m_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (running())
  {
    for (auto it = replies_.begin(); it != replies_.end(); ++it)
      if (it->id == id && (it->type == want1 || it->type == want2))
      {
        out = *it;
        replies_.erase(it);
        return true;
      }
    if (cv_.wait_until(l, deadline) == std::cv_status::timeout)
      return false;
  }
  return false;
}

Reply LoopClient::call(const Request& r, double timeout_s)
{
  Reply rep;
  rep.timeout = timeout_s;
  const uint32_t id = submit(r);
  if (!id)
    rep.status = Reply::kQueueFull;
  else if (!waitReply(id, rep.event, timeout_s))
    rep.status = Reply::kNoAnswer;
  else
    rep.status = rep.event.type == Event::kAccepted ? Reply::kAccepted : Reply::kRejected;
  return rep;
}

Reply LoopClient::runScript(double delay_s, uint32_t& script_id, double timeout_s)
{
  Request r;
  r.type = Request::kRunScript;
  r.script = store_.checkout(script_id);
  if (!r.script)
  {
    Reply rep;
    rep.status = Reply::kNoScript;
    return rep;
  }
  r.start_time = loop_.now() + std::max(0.0, delay_s) + 2 * loop_.config().period;
  Reply rep;
  rep.timeout = timeout_s;
  const uint32_t id = submit(r);
  if (!id)
  {
    store_.giveBack(r.script);  // never reached the loop: no kRetired will come
    rep.status = Reply::kQueueFull;
    return rep;
  }
  // from here on the loop retires the script, answered or not
  if (!waitReply(id, rep.event, timeout_s))
    rep.status = Reply::kNoAnswer;
  else
    rep.status = rep.event.type == Event::kAccepted ? Reply::kAccepted : Reply::kRejected;
  return rep;
}

AdvanceResult LoopClient::advance(const AdvanceRequest& a, const Recorder& recorder, double wall_timeout_s)
{
  AdvanceResult res;
  const double period = loop_.config().period;
  res.message = checkAdvance(a, period);
  if (!res.message.empty())
    return res;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_timeout_s);
  const auto waiting = [&] { return running() && std::chrono::steady_clock::now() < end; };
  const auto nap = [] { std::this_thread::sleep_for(std::chrono::microseconds(100)); };
  CycleRecord r;
  res.start_time = loop_.stoppedRecord(r) ? r.time : 0.0;
  if (!(a.still_velocity > 0.0))
  {
    // runs the cycles and waits until the clock stands still again; the state of its last cycle
    const uint64_t target = loop_.grant(static_cast<uint64_t>(std::llround(a.seconds / period)));
    bool done = false;
    while (!done && waiting())
    {
      done = loop_.reached(target) && loop_.stoppedRecord(r) && r.cycle >= target;
      if (!done)
        nap();
    }
    if (!done)
    {
      res.message = "the loop did not reach cycle " + std::to_string(target) + " within " + seconds(wall_timeout_s) +
                    " s of wall time";
      return res;
    }
  }
  else
  {
    // the experiment's settle rule (skater_bringup experiment, settle_still), evaluated by the
    // loop at each step's last cycle
    const uint64_t step = static_cast<uint64_t>(std::llround(a.check_period / period));
    loop_.grantUntilStill(step, step * period, a.seconds, a.still_velocity, a.still_time);
    bool done = false;
    while (!done && waiting())
    {
      done = !loop_.settling() && loop_.idle() && loop_.stoppedRecord(r) && r.cycle >= loop_.cycles();
      if (!done)
        nap();
    }
    if (!done)
    {
      res.message = "the loop did not settle within " + seconds(wall_timeout_s) + " s of wall time";
      return res;
    }
    res.still = loop_.settledStill();
  }
  // the recorder (save_data, the topics) has every cycle up to the stop before the answer
  CycleRecord latest;
  while (waiting() && !(recorder.latest(latest) && latest.cycle >= r.cycle))
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  res.success = true;
  res.message = "ok";
  res.time = r.time;
  res.cycle = r.cycle;
  res.psi3 = r.psi3;
  res.psi3_dot = r.psi3_dot;
  res.q = r.q;
  return res;
}

}  // namespace skater_driver
