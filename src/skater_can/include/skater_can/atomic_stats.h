// Lock-free counters behind BusStats, shared by the OS-backed transports (SocketCAN, UDP):
// the real-time thread increments, any thread takes a snapshot.
#pragma once

#include <atomic>
#include <cstdint>

#include "skater_can/bus.h"

namespace skater_can
{
struct AtomicBusStats
{
  std::atomic<uint64_t> tx_frames{ 0 }, tx_enobufs{ 0 }, tx_errors{ 0 }, rx_frames{ 0 }, rx_errors{ 0 },
      error_frames{ 0 }, bus_off{ 0 }, restarts{ 0 }, reopens{ 0 };
  std::atomic<bool> is_bus_off{ false }, is_down{ false };
  std::atomic<uint64_t> rx_foreign{ 0 };
  std::atomic<uint64_t> foreign_peer{ 0 };  ///< (IPv4 << 16) | port, host byte order

  static void inc(std::atomic<uint64_t>& c)
  {
    c.fetch_add(1, std::memory_order_relaxed);
  }

  BusStats snapshot() const
  {
    BusStats s;
    s.tx_frames = tx_frames.load(std::memory_order_relaxed);
    s.tx_enobufs = tx_enobufs.load(std::memory_order_relaxed);
    s.tx_errors = tx_errors.load(std::memory_order_relaxed);
    s.rx_frames = rx_frames.load(std::memory_order_relaxed);
    s.rx_errors = rx_errors.load(std::memory_order_relaxed);
    s.error_frames = error_frames.load(std::memory_order_relaxed);
    s.bus_off = bus_off.load(std::memory_order_relaxed);
    s.restarts = restarts.load(std::memory_order_relaxed);
    s.reopens = reopens.load(std::memory_order_relaxed);
    s.is_bus_off = is_bus_off.load(std::memory_order_relaxed);
    s.is_down = is_down.load(std::memory_order_relaxed);
    s.rx_foreign = rx_foreign.load(std::memory_order_relaxed);
    const uint64_t peer = foreign_peer.load(std::memory_order_relaxed);
    s.foreign_addr = static_cast<uint32_t>(peer >> 16);
    s.foreign_port = static_cast<uint16_t>(peer & 0xFFFFU);
    return s;
  }
};

}  // namespace skater_can
