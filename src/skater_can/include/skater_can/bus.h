// The abstract CAN bus every transport implements (SocketCAN, UDP/cannelloni, in-process
// loopback, scripted test bus), and the factory that picks one from a string parameter.
// Modelled on ros_canopen's socketcan_interface (interface.h / dummy.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "skater_can/frame.h"

namespace skater_can
{
/// Bus-level events, from SocketCAN error frames or from the transport itself.
enum class BusEvent : uint8_t
{
  kNone = 0,
  kBusOff,              ///< controller went bus-off (CAN_ERR_BUSOFF)
  kRestarted,           ///< controller restarted after bus-off (CAN_ERR_RESTARTED)
  kErrorPassive,        ///< controller error-passive (CAN_ERR_CRTL_*_PASSIVE)
  kErrorWarning,        ///< controller error-warning level (CAN_ERR_CRTL_*_WARNING)
  kControllerOverflow,  ///< controller RX/TX buffer overflow (CAN_ERR_CRTL_*_OVERFLOW)
  kTxTimeout,           ///< CAN_ERR_TX_TIMEOUT
  kLostArbitration,     ///< CAN_ERR_LOSTARB
  kProtocolViolation,   ///< CAN_ERR_PROT
  kNoAck,               ///< CAN_ERR_ACK
  kBusError,            ///< CAN_ERR_BUSERROR or other error class
  kInterfaceDown,       ///< the network interface went down / disappeared (ENETDOWN, ENODEV)
  kReopened,            ///< the transport reopened its socket after kInterfaceDown
  kTransportError,      ///< malformed datagram or other transport-level failure
};
/// Name of a BusEvent, e.g. "bus-off".
const char* toString(BusEvent event);

/// Outcome of Bus::receive().
enum class ReceiveStatus : uint8_t
{
  kFrame,     ///< a data frame was stored in the output
  kTimeout,   ///< nothing arrived within the timeout
  kBusEvent,  ///< an error frame / bus event; the output holds the raw error frame if any
  kError,     ///< the transport failed (see errno_value, Bus::lastError())
};

struct ReceiveResult
{
  ReceiveStatus status = ReceiveStatus::kTimeout;
  BusEvent event = BusEvent::kNone;  ///< most severe event for kBusEvent/kError
  int errno_value = 0;               ///< OS errno for kError
  bool ok() const
  {
    return status == ReceiveStatus::kFrame;
  }
};

/// Counters since the bus was opened (monotonic, never reset by reopen).
struct BusStats
{
  uint64_t tx_frames = 0;     ///< frames handed to the transport
  uint64_t tx_enobufs = 0;    ///< sends refused with ENOBUFS (TX queue full), survived
  uint64_t tx_errors = 0;     ///< other send failures (interface down, ...)
  uint64_t rx_frames = 0;     ///< data frames received
  uint64_t rx_errors = 0;     ///< receive failures and malformed datagrams
  uint64_t error_frames = 0;  ///< error frames received
  uint64_t bus_off = 0;       ///< bus-off events
  uint64_t restarts = 0;      ///< controller restarts
  uint64_t reopens = 0;       ///< successful socket reopenings after the interface vanished
  bool is_bus_off = false;    ///< last controller state seen was bus-off (cleared by restart)
  bool is_down = false;       ///< the interface is down right now
  /// Datagrams from a sender other than the configured peer (address and port), dropped
  /// unread (UDP transport; 0 elsewhere).
  uint64_t rx_foreign = 0;
  uint32_t foreign_addr = 0;  ///< the last such sender's IPv4 address (host byte order)
  uint16_t foreign_port = 0;  ///< and its UDP port
};

/// "A.B.C.D:PORT" of the last foreign sender in `s`, "" if none.
std::string foreignPeerName(const BusStats& s);

/// Options common to all transports.
struct BusOptions
{
  /// Standard 11-bit IDs to receive; empty = everything. SocketCAN installs them as kernel
  /// CAN_RAW_FILTER entries; the other transports filter in user space the same way.
  std::vector<uint32_t> rx_ids;
  /// Receive error frames / bus events (CAN_RAW_ERR_FILTER on SocketCAN).
  bool error_frames = true;
  /// Minimum time between reopen attempts while the interface is down.
  std::chrono::milliseconds reopen_interval{ 100 };
};

/// A CAN bus endpoint. send() and receive() may be called from different threads (one
/// sender thread, one receiver thread); they neither allocate nor throw on the hot path
/// (SocketCAN, UDP).
class Bus
{
public:
  virtual ~Bus() = default;
  /// Queues one frame for transmission; never blocks. Returns false if the frame was not
  /// queued (TX queue full = ENOBUFS, interface down, ...): counted in stats(); the bus stays
  /// usable and retries a reopen when the interface had vanished.
  virtual bool send(const Frame& frame) = 0;
  /// Waits up to `timeout` (0 = poll) for one frame or bus event. On kFrame, `frame` holds the
  /// frame with its receive timestamp (ns since the epoch, kernel time where available).
  virtual ReceiveResult receive(Frame& frame, std::chrono::nanoseconds timeout) = 0;
  /// A snapshot of the counters.
  virtual BusStats stats() const = 0;
  /// The spec this bus was opened with, e.g. "vcan0", "udp://127.0.0.1:20000".
  virtual std::string description() const = 0;
  /// The last error as text (allocates; not for the real-time loop). Empty if none.
  virtual std::string lastError() const = 0;
};

/// Opens a transport from a string parameter:
///  - "vcan0", "can0", "socketcan://can1": SocketCAN raw socket on that interface;
///  - "udp://HOST:PORT[?local=LPORT]": cannelloni-compatible CAN-over-UDP, sending to
///    HOST:PORT and listening on LPORT (default: PORT). Same-host pair: the driver uses
///    "udp://127.0.0.1:20001?local=20000", the box/simulator "udp://127.0.0.1:20000?local=20001";
///  - "loopback://NAME": in-process loopback bus; all buses of one NAME see each other.
/// @throw std::invalid_argument for a malformed spec (message names it and the accepted forms)
/// @throw std::runtime_error when the transport cannot be opened (message names the OS error)
std::unique_ptr<Bus> openBus(const std::string& spec, const BusOptions& options = BusOptions());

/// The RX IDs a driver wants (sensor, heartbeat, emergency) and a box/simulator wants (command).
std::vector<uint32_t> driverRxIds();
std::vector<uint32_t> boxRxIds();

/// True if `id` passes `rx_ids` (empty list = pass everything); error frames always pass.
bool passesFilter(const std::vector<uint32_t>& rx_ids, uint32_t id);

}  // namespace skater_can
