// Lock-free single-producer single-consumer ring buffer: the handoff between the real-time loop
// and the ROS threads (both ways). Capacity fixed at construction; push/pop never allocate,
// never block; a full queue rejects the push (the producer counts the drop).
#pragma once

#include <atomic>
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
  explicit SpscQueue(std::size_t capacity) : size_(capacity + 1), buf_(new T[capacity + 1]) {}

  /// Producer only. @return false (and drops `v`) if the queue is full.
  bool push(const T& v) noexcept
  {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    const std::size_t n = h + 1 == size_ ? 0 : h + 1;
    if (n == tail_.load(std::memory_order_acquire)) return false;
    buf_[h] = v;
    head_.store(n, std::memory_order_release);
    return true;
  }
  /// Consumer only. @return false if empty.
  bool pop(T& v) noexcept
  {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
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
  std::size_t capacity() const noexcept { return size_ - 1; }

private:
  const std::size_t size_;
  std::unique_ptr<T[]> buf_;
  alignas(64) std::atomic<std::size_t> head_{ 0 };
  alignas(64) std::atomic<std::size_t> tail_{ 0 };
};

}  // namespace skater_driver
