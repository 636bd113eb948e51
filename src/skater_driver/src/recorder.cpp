// Record history for save data (recorder.h).
#include "skater_driver/recorder.h"

#include <skater_can/candump_log.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace skater_driver
{
Recorder::Recorder(std::size_t max_records, std::size_t max_frames) : rec_(max_records), fr_(max_frames)
{
}

void Recorder::add(const CycleRecord& r)
{
  std::lock_guard<std::mutex> l(m_);
  rec_[rec_head_] = r;
  rec_head_ = (rec_head_ + 1) % rec_.size();
  if (rec_count_ < rec_.size())
    ++rec_count_;
  if (r.script_time >= 0.0)
  {
    if (!in_script_)
      script_first_ = r.cycle;
    in_script_ = true;
    have_script_ = true;
    script_last_ = r.cycle;
  }
  else
  {
    in_script_ = false;
  }
}

void Recorder::addFrame(const RawFrame& f)
{
  std::lock_guard<std::mutex> l(m_);
  fr_[fr_head_] = f;
  fr_head_ = (fr_head_ + 1) % fr_.size();
  if (fr_count_ < fr_.size())
    ++fr_count_;
}

bool Recorder::latest(CycleRecord& r) const
{
  std::lock_guard<std::mutex> l(m_);
  if (!rec_count_)
    return false;
  r = rec_[(rec_head_ + rec_.size() - 1) % rec_.size()];
  return true;
}

std::size_t Recorder::size() const
{
  std::lock_guard<std::mutex> l(m_);
  return rec_count_;
}

bool Recorder::contiguous(const std::vector<CycleRecord>& r, std::string& gap)
{
  for (std::size_t i = 1; i < r.size(); ++i)
  {
    if (r[i].cycle != r[i - 1].cycle + 1)
    {
      gap = "cycle " + std::to_string(r[i - 1].cycle) + " followed by " + std::to_string(r[i].cycle);
      return false;
    }
    if (static_cast<uint8_t>(r[i - 1].seq_sent + 1) != r[i].seq_sent)
    {
      gap = "command seq " + std::to_string(r[i - 1].seq_sent) + " followed by " + std::to_string(r[i].seq_sent) +
            " at cycle " + std::to_string(r[i].cycle);
      return false;
    }
  }
  return true;
}

Recorder::Window Recorder::cycles(uint64_t first, uint64_t last) const
{
  Window w;
  {
    std::lock_guard<std::mutex> l(m_);
    const std::size_t start = (rec_head_ + rec_.size() - rec_count_) % rec_.size();
    for (std::size_t k = 0; k < rec_count_; ++k)
    {
      const CycleRecord& r = rec_[(start + k) % rec_.size()];
      if (r.cycle >= first && r.cycle <= last)
        w.records.push_back(r);
    }
    const std::size_t fs = (fr_head_ + fr_.size() - fr_count_) % fr_.size();
    for (std::size_t k = 0; k < fr_count_; ++k)
    {
      const RawFrame& f = fr_[(fs + k) % fr_.size()];
      if (f.cycle >= first && f.cycle <= last)
        w.frames.push_back(f);
    }
  }
  w.contiguous = contiguous(w.records, w.gap);
  if (!w.records.empty() && (w.records.front().cycle != first || w.records.back().cycle != last))
  {
    w.contiguous = false;
    w.gap = "window cycles " + std::to_string(first) + ".." + std::to_string(last) + " but history holds " +
            std::to_string(w.records.front().cycle) + ".." + std::to_string(w.records.back().cycle);
  }
  return w;
}

Recorder::Window Recorder::lastSeconds(double seconds) const
{
  uint64_t first = 0, last = 0;
  {
    std::lock_guard<std::mutex> l(m_);
    if (!rec_count_)
      return Window();
    const CycleRecord& newest = rec_[(rec_head_ + rec_.size() - 1) % rec_.size()];
    last = newest.cycle;
    const std::size_t start = (rec_head_ + rec_.size() - rec_count_) % rec_.size();
    first = rec_[start].cycle;
    for (std::size_t k = 0; k < rec_count_; ++k)
    {
      const CycleRecord& r = rec_[(start + k) % rec_.size()];
      if (r.time >= newest.time - seconds)
      {
        first = r.cycle;
        break;
      }
    }
  }
  return cycles(first, last);
}

Recorder::Window Recorder::lastScript() const
{
  uint64_t first, last;
  {
    std::lock_guard<std::mutex> l(m_);
    if (!have_script_)
      return Window();
    first = script_first_;
    last = script_last_;
  }
  return cycles(first, last);
}

SavePaths savePaths(const std::string& data_dir, const std::string& bag_path, const std::string& candump_path,
                    uint64_t wall_ms)
{
  std::string dir = data_dir;
  if (dir.empty())
  {
    const char* rh = std::getenv("ROS_HOME");
    const char* home = std::getenv("HOME");
    dir = rh ? rh : std::string(home ? home : "/tmp") + "/.ros";
  }
  SavePaths p;
  p.bag = bag_path.empty() ? dir + "/skater_" + std::to_string(wall_ms) + ".bag" : bag_path;
  if (!candump_path.empty())
  {
    p.candump = candump_path;
    return p;
  }
  std::string b = p.bag;
  if (b.size() > 4 && b.compare(b.size() - 4, 4, ".bag") == 0)
    b.resize(b.size() - 4);
  p.candump = b + ".log";
  return p;
}

void writeCandump(const Recorder::Window& w, const std::string& path, const std::string& iface)
{
  std::ofstream log(path);
  if (!log)
    throw std::runtime_error("cannot write " + path);
  skater_can::CandumpWriter wr(log, iface);
  for (const RawFrame& f : w.frames)
  {
    skater_can::Frame fr = f.frame;
    if (fr.timestamp.count() == 0)
      fr.timestamp = std::chrono::nanoseconds(1);
    wr.write(fr, f.tx ? 'T' : 'R');
  }
  log.close();
  if (!log)
    throw std::runtime_error("error writing " + path);
}

}  // namespace skater_driver
