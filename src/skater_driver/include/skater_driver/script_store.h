// Who owns a script while the real-time loop follows it: this store, always.
//
// Lifetime (doc/driver.md "The loop"): the non-real-time side builds a script (that allocates)
// and load()s it; run_script checkout()s the loaded one, which moves it to the store's in-use
// set and gives a borrowed pointer for Request::kRunScript. The loop only reads through that
// pointer; it never frees, never calls the store, and reports Event::kRetired for it exactly once
// per kRunScript request it handled (at the script's end, when it is refused, aborted, disabled,
// stopped by a fault or by a new calibration). Only then does the non-RT side retire() it, and
// only retire() (or giveBack() of a request that never reached the loop) frees an in-use script.
// A script loaded but never run is freed when the next one is loaded. The store must outlive
// the loop's use: destroy it after RtLoop::stop().
//
// Thread-safe for any number of non-RT threads (service callbacks, the event thread): one
// internal mutex, which the real-time thread never takes. ROS-free.
#pragma once

#include "skater_driver/script.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

namespace skater_driver
{
class ScriptStore
{
public:
  /// Keep `s` as the loaded script (freeing a loaded one that was never run).
  /// @return its script id (1, 2, ...).
  uint32_t load(std::unique_ptr<ScriptInterpolator> s);
  /// Hand the loaded script out for a run: it moves to the in-use set (no longer loaded).
  /// @return the borrowed pointer and its id; nullptr if none is loaded.
  const ScriptInterpolator* checkout(uint32_t& id);
  /// The loop retired `s` (Event::kRetired): free it. @return false for a pointer not in use
  /// (unknown, or retired already), which is left alone.
  bool retire(const ScriptInterpolator* s);
  /// The request carrying `s` never reached the loop (its queue was full): `s` is loaded again,
  /// unless another script was loaded meanwhile (then it is freed). @return false if not in use.
  bool giveBack(const ScriptInterpolator* s);

  /// A script is loaded (not yet handed out); its id in `id` if given.
  bool loaded(uint32_t* id = nullptr) const;
  /// Scripts handed to the loop and not retired yet.
  std::size_t inUse() const;
  /// `s` is alive in the store (loaded or in use).
  bool owns(const ScriptInterpolator* s) const;

private:
  struct Entry
  {
    std::unique_ptr<ScriptInterpolator> script;
    uint32_t id = 0;
  };
  mutable std::mutex m_;
  Entry loaded_;
  std::map<const ScriptInterpolator*, Entry> in_use_;
  uint32_t next_id_ = 1;
};

}  // namespace skater_driver
