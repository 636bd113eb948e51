// The script's progress (progress.h).
#include "skater_driver/progress.h"

#include <algorithm>
#include <cmath>

namespace skater_driver
{
RunOutcome runOutcome(uint32_t script_id, const ProgressReport& report)
{
  if (report.script_id != script_id)
    return RunOutcome::kReplaced;
  switch (report.state)
  {
    case ProgressReport::kDone:
      return RunOutcome::kSucceeded;
    case ProgressReport::kAborted:
      return RunOutcome::kAborted;
    case ProgressReport::kWaiting:
    case ProgressReport::kRunning:
      return RunOutcome::kPending;
    case ProgressReport::kNone:
    case ProgressReport::kLoaded:
      break;
  }
  // none: a later script was refused (the tracker keeps the id); loaded: this one again
  return RunOutcome::kReplaced;
}

void ProgressTracker::loaded(uint32_t script_id, double duration)
{
  std::lock_guard<std::mutex> l(m_);
  const double psi3 = p_.psi3;
  p_ = ProgressReport();
  p_.state = ProgressReport::kLoaded;
  p_.script_id = script_id;
  p_.duration = duration;
  p_.psi3 = psi3;
  p_.message = "loaded";
  sum_sq_ = { { 0, 0 } };
  n_ = 0;
}

void ProgressTracker::refused(const std::string& why)
{
  std::lock_guard<std::mutex> l(m_);
  p_.state = ProgressReport::kNone;
  p_.message = why;
}

void ProgressTracker::starting(bool delayed)
{
  std::lock_guard<std::mutex> l(m_);
  p_.state = ProgressReport::kWaiting;
  p_.message = delayed ? "waiting for the start time" : "starting";
}

void ProgressTracker::add(const CycleRecord& r)
{
  std::lock_guard<std::mutex> l(m_);
  if (r.script_time >= 0.0)
  {
    if (!in_run_)
    {
      sum_sq_ = { { 0, 0 } };
      p_.max_error = { { 0, 0 } };
      n_ = 0;
      p_.psi3_start = r.psi3;
      p_.state = ProgressReport::kRunning;
    }
    in_run_ = true;
    ++n_;
    for (int j = 0; j < 2; ++j)
    {
      sum_sq_[j] += r.e[j] * r.e[j];
      p_.max_error[j] = std::max(p_.max_error[j], std::abs(r.e[j]));
      p_.rms_error[j] = std::sqrt(sum_sq_[j] / n_);
    }
    p_.elapsed = r.script_time;
  }
  else
  {
    in_run_ = false;
  }
  p_.psi3 = r.psi3;
}

void ProgressTracker::done()
{
  std::lock_guard<std::mutex> l(m_);
  p_.state = ProgressReport::kDone;
  p_.message = "done";
}

bool ProgressTracker::abort(const std::string& why)
{
  std::lock_guard<std::mutex> l(m_);
  if (p_.state != ProgressReport::kRunning && p_.state != ProgressReport::kWaiting)
    return false;
  p_.state = ProgressReport::kAborted;
  p_.message = why;
  return true;
}

ProgressReport ProgressTracker::snapshot() const
{
  std::lock_guard<std::mutex> l(m_);
  ProgressReport r = p_;
  r.fraction = r.state == ProgressReport::kDone ? 1.0 :
               r.duration > 0                   ? std::min(1.0, std::max(0.0, r.elapsed / r.duration)) :
                                                  0.0;
  return r;
}

ProgressReport::State ProgressTracker::state() const
{
  std::lock_guard<std::mutex> l(m_);
  return p_.state;
}

}  // namespace skater_driver
