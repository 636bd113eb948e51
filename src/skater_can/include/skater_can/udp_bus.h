// CAN over UDP in cannelloni's wire format (version 2), so the driver and the simulator can
// meet on a machine whose kernel has no CAN, and the driver can reach a remote rig's can0
// through a stock `cannelloni -I can0 -R <us> -r <port> -l <port>`.
//
// Datagram = header {u8 version = 2, u8 op_code = 0 (DATA), u8 seq_no, u16 count (BE)} then
// `count` frames {u32 can_id (BE, Linux flag bits), u8 len, len data bytes}; a len with bit 7
// set marks a CAN FD frame (followed by a flags byte), which this classic-CAN bus rejects.
#pragma once

#include <netinet/in.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "skater_can/atomic_stats.h"
#include "skater_can/bus.h"

namespace skater_can
{
constexpr uint8_t kCannelloniVersion = 2;
constexpr uint8_t kCannelloniOpData = 0;
constexpr size_t kCannelloniHeaderSize = 5;
constexpr size_t kCannelloniMaxDatagram = 1500;

/// Appends one classic frame in cannelloni encoding to `out` at `pos`; returns the new pos,
/// or 0 if it does not fit in `cap` bytes.
size_t cannelloniPutFrame(const Frame& frame, uint8_t* out, size_t pos, size_t cap);
/// Writes a cannelloni DATA header for `count` frames.
void cannelloniPutHeader(uint8_t* out, uint8_t seq_no, uint16_t count);

/// A cannelloni-compatible UDP endpoint: one datagram per sent frame (count = 1), any
/// number of frames per received datagram. Only datagrams from the peer's address *and* port
/// (remote_host:remote_port, where the peer both listens and sends from) are accepted; others
/// are dropped unread and counted (BusStats::rx_foreign, the last sender in foreign_addr/port).
/// Receive timestamps are the kernel's (SO_TIMESTAMPNS).
class UdpBus : public Bus
{
public:
  /// Binds `bind_address`:`local_port` (default loopback: nothing off this host can reach it;
  /// "0.0.0.0" or an interface address exposes it, see doc/protocol.md "Threat model") and
  /// sends to `remote_host`:`remote_port` (numeric IPv4 or a resolvable name).
  /// @throw std::runtime_error naming the address and the OS error if the socket cannot be set up
  UdpBus(const std::string& remote_host, uint16_t remote_port, uint16_t local_port,
         const BusOptions& options = BusOptions(), std::string description = "",
         const std::string& bind_address = "127.0.0.1");
  ~UdpBus() override;
  UdpBus(const UdpBus&) = delete;
  UdpBus& operator=(const UdpBus&) = delete;

  bool send(const Frame& frame) override;
  ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) override;
  BusStats stats() const override;
  std::string description() const override
  {
    return description_;
  }
  std::string lastError() const override;
  /// The local UDP port actually bound (useful with local_port = 0).
  uint16_t localPort() const
  {
    return local_port_;
  }

private:
  void setError(const char* what, int err);
  int fd_ = -1;
  sockaddr_in remote_{};
  uint16_t local_port_ = 0;
  BusOptions options_;
  std::string description_;
  std::atomic<uint8_t> tx_seq_{ 0 };
  // Receive side (receiver thread only): frames of the current datagram not yet returned.
  std::array<uint8_t, kCannelloniMaxDatagram> rx_buf_{};
  size_t rx_len_ = 0;
  size_t rx_pos_ = 0;
  size_t rx_left_ = 0;
  std::chrono::nanoseconds rx_stamp_{ 0 };
  AtomicBusStats stats_;
  mutable std::mutex error_mutex_;  // guards last_error_ (set with try_lock from hot paths)
  std::string last_error_;
};

}  // namespace skater_can
