// History of the loop's per-cycle records and raw CAN frames on the non-real-time side (ring
// buffers sized at start-up), for the save-data service: windows by time or by the last script
// run, and the check that no sample was dropped (contiguous cycle and sequence numbers).
// Thread-safe (internal mutex, never taken by the real-time loop).
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/rt_loop.h"

#include <mutex>
#include <string>
#include <vector>

namespace skater_driver
{
class Recorder
{
public:
  Recorder(std::size_t max_records, std::size_t max_frames);

  void add(const CycleRecord& r);
  void addFrame(const RawFrame& f);

  struct Window
  {
    std::vector<CycleRecord> records;
    std::vector<RawFrame> frames;  ///< frames of the same cycles
    bool contiguous = true;
    std::string gap;  ///< first discontinuity, if any
  };
  /// The last `seconds` of loop time.
  Window lastSeconds(double seconds) const;
  /// The cycles of the last script run (first..last record with script_time >= 0); empty if none.
  Window lastScript() const;
  /// Cycles [first, last].
  Window cycles(uint64_t first, uint64_t last) const;

  /// True if cycle numbers increase by exactly 1 and seq_sent by 1 (mod 256); else `gap` says where.
  static bool contiguous(const std::vector<CycleRecord>& r, std::string& gap);

  bool latest(CycleRecord& r) const;
  std::size_t size() const;

private:
  mutable std::mutex m_;
  std::vector<CycleRecord> rec_;
  std::size_t rec_head_ = 0, rec_count_ = 0;
  std::vector<RawFrame> fr_;
  std::size_t fr_head_ = 0, fr_count_ = 0;
  uint64_t script_first_ = 0, script_last_ = 0;
  bool in_script_ = false, have_script_ = false;
};

/// Where save_data writes (non-RT).
struct SavePaths
{
  std::string bag;      ///< the samples (rosbag, written by the node)
  std::string candump;  ///< the raw frames (candump log)
};
/// bag = bag_path, else DIR/skater_<wall_ms>.bag with DIR = data_dir, else $ROS_HOME, else
/// $HOME/.ros (/tmp/.ros without HOME); candump = candump_path, else the bag's name with .log.
SavePaths savePaths(const std::string& data_dir, const std::string& bag_path, const std::string& candump_path,
                    uint64_t wall_ms);

/// Writes the window's raw frames to `path` as a candump log ("(stamp) iface ID#DATA T|R"):
/// transmitted frames carry their send time, received ones the kernel's receive time (both
/// CLOCK_REALTIME). @throw std::runtime_error naming the file
void writeCandump(const Recorder::Window& w, const std::string& path, const std::string& iface);

}  // namespace skater_driver
