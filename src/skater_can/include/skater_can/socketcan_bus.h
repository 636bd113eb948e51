// Linux SocketCAN transport: a PF_CAN/SOCK_RAW/CAN_RAW socket on a named interface (can0,
// vcan0) with kernel receive filters (CAN_RAW_FILTER), error frames (CAN_RAW_ERR_FILTER)
// decoded into BusEvents (bus-off, restart, ...), kernel receive timestamps (SO_TIMESTAMPNS
// via recvmsg), ENOBUFS on send counted and survived, and the socket reopened when the
// interface goes down/disappears and comes back.
#pragma once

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
  /// @throw std::invalid_argument if the name is empty or longer than IFNAMSIZ-1
  /// @throw std::runtime_error naming the interface and OS error if it cannot be opened
  explicit SocketCanBus(const std::string& interface, const BusOptions& options = BusOptions());
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  bool send(const Frame& frame) override;
  ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) override;
  BusStats stats() const override { return stats_.snapshot(); }
  std::string description() const override { return interface_; }
  std::string lastError() const override;

private:
  /// Creates, configures and binds a socket; returns fd or -1 with errno set; `what` names the step.
  int openSocket(const char** what) const;
  /// Called on ENETDOWN/ENODEV/ENXIO: marks the interface down and drops the socket.
  void markDown(int err, const char* what);
  /// If down and the reopen interval passed, tries to reopen; true if a socket is open.
  bool ensureOpen();
  void setError(const char* what, int err);

  std::string interface_;
  BusOptions options_;
  std::atomic<int> fd_{ -1 };
  std::mutex reopen_mutex_;  // serialises reopen between sender and receiver threads (try_lock)
  std::chrono::steady_clock::time_point next_reopen_{};
  AtomicBusStats stats_;
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::atomic<bool> report_reopen_{ false };
};

}  // namespace skater_can
