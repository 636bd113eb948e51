// Linux SocketCAN transport: a PF_CAN/SOCK_RAW/CAN_RAW socket on a named interface (can0,
// vcan0) with kernel receive filters (CAN_RAW_FILTER), error frames (CAN_RAW_ERR_FILTER)
// decoded into BusEvents (bus-off, restart, ...), kernel receive timestamps (SO_TIMESTAMPNS
// via recvmsg), ENOBUFS on send counted and survived, and the socket reopened when the
// interface goes down/disappears and comes back.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <mutex>
#include <string>

#include "skater_can/atomic_stats.h"
#include "skater_can/bus.h"

namespace skater_can
{
/// Maps a SocketCAN error frame (can_id with kErrFlag) to its most severe BusEvent.
BusEvent classifyErrorFrame(const Frame& error_frame);

/// True if this kernel can create PF_CAN raw sockets (module can-raw present).
bool socketCanAvailable();

class SocketCanBus : public Bus
{
public:
  /// Opens `interface` (e.g. "vcan0").
  /// @throw std::invalid_argument if the name is empty or longer than IFNAMSIZ-1, or the
  ///        options hold more than 64 rx ids or an id above 0x7FF
  /// @throw std::runtime_error naming the interface and OS error if it cannot be opened
  explicit SocketCanBus(const std::string& interface, const BusOptions& options = BusOptions());
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  bool send(const Frame& frame) override;
  ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) override;
  BusStats stats() const override
  {
    return stats_.snapshot();
  }
  std::string description() const override
  {
    return interface_;
  }
  std::string lastError() const override;

protected:
  /// The write(2) of one struct can_frame; returns bytes written or -1 with errno set.
  /// A seam for tests (vcan never fills its TX queue, so ENOBUFS cannot be provoked there).
  virtual ssize_t writeFrame(int fd, const void* can_frame, size_t size);

private:
  /// Creates, configures and binds a socket; returns fd or -1 with errno set; `what` names the step.
  int openSocket(const char** what) const;
  /// Called on ENETDOWN/ENODEV/ENXIO: marks the interface down (reopen due after the interval).
  void markDown(int err, const char* what);
  /// If down and the reopen interval passed, opens a new socket and dup2()s it onto fd_ (the
  /// descriptor number never changes, so the other thread is never left with a stale fd);
  /// true if the bus is usable.
  bool ensureOpen();
  void setError(const char* what, int err);

  std::string interface_;
  BusOptions options_;
  std::atomic<int> fd_{ -1 };  // set once in the constructor; reopen replaces it via dup2
  std::mutex reopen_mutex_;    // serialises reopen between sender and receiver threads (try_lock)
  std::chrono::steady_clock::time_point next_reopen_{};
  AtomicBusStats stats_;
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::atomic<bool> report_reopen_{ false };
};

}  // namespace skater_can
