// Loop timing statistics kept inside the real-time loop without allocation: histograms (1 us
// bins) of the wake-up latency (jitter = actual wake - deadline), of the period between wake-ups
// and of the compute time per cycle, plus counters of late/overrun cycles. Written by the RT
// thread with relaxed atomics; read by any thread as a snapshot (percentiles computed there).
#pragma once

#include <array>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace skater_driver
{
/// A fixed 1 us-bin histogram with an overflow bin and exact max, RT-safe to record into.
template <std::size_t kBins>
class Histogram
{
public:
  void record(int64_t ns)
  {
    if (ns < 0)
      ns = 0;
    const uint64_t us = static_cast<uint64_t>(ns) / 1000U;
    bins_[us < kBins ? us : kBins].fetch_add(1, std::memory_order_relaxed);
    count_.fetch_add(1, std::memory_order_relaxed);
    sum_ns_.fetch_add(static_cast<uint64_t>(ns), std::memory_order_relaxed);
    uint64_t m = max_ns_.load(std::memory_order_relaxed);
    while (static_cast<uint64_t>(ns) > m &&
           !max_ns_.compare_exchange_weak(m, static_cast<uint64_t>(ns), std::memory_order_relaxed))
    {
    }
  }
  void clear()
  {
    for (auto& b : bins_)
      b.store(0, std::memory_order_relaxed);
    count_.store(0);
    sum_ns_.store(0);
    max_ns_.store(0);
  }
  /// Snapshot into plain numbers (allocates).
  struct Snapshot
  {
    std::vector<uint64_t> bins;  ///< kBins + 1 entries; last = overflow
    uint64_t count = 0;
    double mean_us = 0.0;
    double max_us = 0.0;
    /// p in [0, 1]: upper edge [us] of the bin holding the p-quantile (max if in the overflow).
    double percentile(double p) const;
  };
  Snapshot snapshot() const
  {
    Snapshot s;
    s.bins.resize(kBins + 1);
    for (std::size_t i = 0; i <= kBins; ++i)
      s.bins[i] = bins_[i].load(std::memory_order_relaxed);
    s.count = count_.load(std::memory_order_relaxed);
    s.max_us = max_ns_.load(std::memory_order_relaxed) / 1000.0;
    s.mean_us = s.count ? sum_ns_.load(std::memory_order_relaxed) / 1000.0 / s.count : 0.0;
    return s;
  }

private:
  std::array<std::atomic<uint32_t>, kBins + 1> bins_{};
  std::atomic<uint64_t> count_{ 0 };
  std::atomic<uint64_t> sum_ns_{ 0 };
  std::atomic<uint64_t> max_ns_{ 0 };
};

template <std::size_t kBins>
double Histogram<kBins>::Snapshot::percentile(double p) const
{
  if (count == 0)
    return 0.0;
  const double target = p * static_cast<double>(count);
  uint64_t acc = 0;
  for (std::size_t i = 0; i < bins.size(); ++i)
  {
    acc += bins[i];
    if (static_cast<double>(acc) >= target && acc > 0)
      return i < kBins ? std::min(static_cast<double>(i + 1), max_us) : max_us;
  }
  return max_us;
}

/// Everything the loop measures about its own timing.
struct TimingStats
{
  Histogram<5000> wake_latency;  ///< actual wake-up - deadline [ns], bins of 1 us up to 5 ms
  Histogram<5000> period;        ///< time between consecutive wake-ups
  Histogram<1000> compute;       ///< control computation per cycle: step + encode (no syscalls)
  Histogram<2000> work;          ///< whole cycle after wake-up: receive, compute, send, handoff
  std::atomic<uint64_t> cycles{ 0 };
  std::atomic<uint64_t> late{ 0 };      ///< woke more than one period after the deadline
  std::atomic<uint64_t> skipped{ 0 };   ///< deadlines skipped (not caught up) after a late wake
  std::atomic<uint64_t> overruns{ 0 };  ///< compute finished after the next deadline

  void clear()
  {
    wake_latency.clear();
    period.clear();
    compute.clear();
    work.clear();
    cycles = 0;
    late = 0;
    skipped = 0;
    overruns = 0;
  }
};

/// One line: cycles, wake latency p50/p99/p99.9/max, late (skipped), overruns, compute
/// p50/p99/max (for get_state; allocates).
inline std::string timingSummary(const TimingStats& t)
{
  const auto w = t.wake_latency.snapshot();
  const auto c = t.compute.snapshot();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "cycles %llu, wake latency p50 %.0f p99 %.0f p99.9 %.0f max %.0f us, late %llu (skipped %llu), "
                "overruns %llu, compute p50 %.0f p99 %.0f max %.0f us",
                (unsigned long long)t.cycles.load(), w.percentile(0.5), w.percentile(0.99), w.percentile(0.999),
                w.max_us, (unsigned long long)t.late.load(), (unsigned long long)t.skipped.load(),
                (unsigned long long)t.overruns.load(), c.percentile(0.5), c.percentile(0.99), c.max_us);
  return buf;
}

}  // namespace skater_driver
