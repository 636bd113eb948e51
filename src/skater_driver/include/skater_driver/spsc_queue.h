// Lock-free single-producer single-consumer handoffs between the real-time loop and the ROS
// threads (both ways): SpscQueue, a ring buffer (capacity fixed at construction; push/pop never
// allocate, never block; a full queue rejects the push, the producer counts the drop), and
// LatestValue, a triple buffer for "the last value written" (the writer never waits).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace skater_driver
{
template <typename T>
class SpscQueue
{
  static_assert(std::is_nothrow_copy_assignable<T>::value, "T must be nothrow copy-assignable");

public:
  /// @param capacity usable slots (>= 1); storage is allocated here, once.
  explicit SpscQueue(std::size_t capacity) : size_(capacity + 1), buf_(new T[capacity + 1])
  {
  }

  /// Producer only. @return false (and drops `v`) if the queue is full.
  bool push(const T& v) noexcept
  {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    const std::size_t n = h + 1 == size_ ? 0 : h + 1;
    if (n == tail_.load(std::memory_order_acquire))
      return false;
    buf_[h] = v;
    head_.store(n, std::memory_order_release);
    return true;
  }
  /// Consumer only. @return false if empty.
  bool pop(T& v) noexcept
  {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire))
      return false;
    v = buf_[t];
    tail_.store(t + 1 == size_ ? 0 : t + 1, std::memory_order_release);
    return true;
  }
  /// Approximate number of queued items (exact when called by either side while the other idles).
  std::size_t size() const noexcept
  {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return h >= t ? h - t : h + size_ - t;
  }
  std::size_t capacity() const noexcept
  {
    return size_ - 1;
  }

private:
  const std::size_t size_;
  std::unique_ptr<T[]> buf_;
  alignas(64) std::atomic<std::size_t> head_{ 0 };
  alignas(64) std::atomic<std::size_t> tail_{ 0 };
};

/// The latest value from one writer to one reader, lock-free (a triple buffer): the writer
/// writes into its own slot and swaps it with the middle one; the reader, when the middle is
/// fresh, swaps it with its own. Neither ever waits for the other, and the reader always gets a
/// complete value (never one being written). Several readers serialise themselves (e.g. with a
/// mutex the writer never takes).
template <typename T>
class LatestValue
{
  static_assert(std::is_nothrow_copy_assignable<T>::value, "T must be nothrow copy-assignable");

public:
  /// Writer only.
  void write(const T& v) noexcept
  {
    buf_[back_] = v;
    back_ = middle_.exchange(static_cast<uint8_t>(back_ | kFresh), std::memory_order_acq_rel) & kIndex;
  }
  /// Reader only. @return false if nothing has been written yet.
  bool read(T& out) noexcept
  {
    if (middle_.load(std::memory_order_acquire) & kFresh)
    {
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
      have_ = true;
    }
    if (!have_)
      return false;
    out = buf_[front_];
    return true;
  }

private:
  static constexpr uint8_t kIndex = 3, kFresh = 4;
  std::array<T, 3> buf_{};
  alignas(64) std::atomic<uint8_t> middle_{ 1 };
  alignas(64) uint8_t back_ = 0;   // the writer's slot
  alignas(64) uint8_t front_ = 2;  // the reader's slot
  bool have_ = false;
};

}  // namespace skater_driver
