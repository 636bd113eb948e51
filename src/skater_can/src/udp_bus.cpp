// cannelloni-compatible CAN-over-UDP transport (format version 2, see udp_bus.h).
#include "skater_can/udp_bus.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#include "os_util.h"

namespace skater_can
{
size_t cannelloniPutFrame(const Frame& frame, uint8_t* out, size_t pos, size_t cap)
{
  if (frame.dlc > kMaxDlc || pos + 5 + frame.dlc > cap)
    return 0;
  const uint32_t id = frame.id;
  out[pos++] = static_cast<uint8_t>(id >> 24);
  out[pos++] = static_cast<uint8_t>(id >> 16);
  out[pos++] = static_cast<uint8_t>(id >> 8);
  out[pos++] = static_cast<uint8_t>(id);
  out[pos++] = frame.dlc;
  for (uint8_t i = 0; i < frame.dlc; ++i)
    out[pos++] = frame.data[i];
  return pos;
}

void cannelloniPutHeader(uint8_t* out, uint8_t seq_no, uint16_t count)
{
  out[0] = kCannelloniVersion;
  out[1] = kCannelloniOpData;
  out[2] = seq_no;
  out[3] = static_cast<uint8_t>(count >> 8);
  out[4] = static_cast<uint8_t>(count);
}

UdpBus::UdpBus(const std::string& remote_host, uint16_t remote_port, uint16_t local_port, const BusOptions& options,
               std::string description, const std::string& bind_address)
  : options_(options), description_(std::move(description))
{
  if (description_.empty())
    description_ = "udp://" + remote_host + ":" + std::to_string(remote_port) + "?local=" + std::to_string(local_port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int gai = getaddrinfo(remote_host.c_str(), nullptr, &hints, &res);
  if (gai != 0 || res == nullptr)
    throw std::runtime_error("udp bus: cannot resolve remote host '" + remote_host + "': " + gai_strerror(gai));
  remote_ = *reinterpret_cast<sockaddr_in*>(res->ai_addr);
  remote_.sin_port = htons(remote_port);
  freeaddrinfo(res);

  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0)
    throw std::runtime_error(detail::errnoText("udp bus: socket()", errno));
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  if (inet_pton(AF_INET, bind_address.c_str(), &local.sin_addr) != 1)
  {
    close(fd_);
    throw std::runtime_error("udp bus: bind address '" + bind_address + "' is not a numeric IPv4 address");
  }
  local.sin_port = htons(local_port);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) < 0)
  {
    const int err = errno;
    close(fd_);
    throw std::runtime_error(
        detail::errnoText(("udp bus: bind to " + bind_address + ":" + std::to_string(local_port)).c_str(), err));
  }
  socklen_t len = sizeof local;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
  local_port_ = ntohs(local.sin_port);
}

UdpBus::~UdpBus()
{
  if (fd_ >= 0)
    close(fd_);
}

void UdpBus::setError(const char* what, int err)
{
  std::unique_lock<std::mutex> lock(error_mutex_, std::try_to_lock);
  if (lock.owns_lock())
    last_error_ = detail::errnoText(what, err);
}

std::string UdpBus::lastError() const
{
  std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

bool UdpBus::send(const Frame& frame)
{
  uint8_t buf[kCannelloniHeaderSize + 5 + kMaxDlc];
  const size_t len = cannelloniPutFrame(frame, buf, kCannelloniHeaderSize, sizeof buf);
  if (len == 0)
  {
    AtomicBusStats::inc(stats_.tx_errors);
    return false;
  }
  cannelloniPutHeader(buf, tx_seq_.fetch_add(1, std::memory_order_relaxed), 1);
  ssize_t n;
  do
    n = sendto(fd_, buf, len, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&remote_), sizeof remote_);
  while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(len))
  {
    AtomicBusStats::inc(stats_.tx_frames);
    return true;
  }
  const int err = n < 0 ? errno : EMSGSIZE;
  if (err == ENOBUFS || err == EAGAIN)
    AtomicBusStats::inc(stats_.tx_enobufs);
  else
    AtomicBusStats::inc(stats_.tx_errors);  // e.g. ECONNREFUSED from an earlier ICMP: survived
  setError("udp bus: sendto", err);
  return false;
}

ReceiveResult UdpBus::receive(Frame& frame, std::chrono::nanoseconds timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;)
  {
    // Return the next frame of the current datagram, if any.
    while (rx_left_ > 0)
    {
      --rx_left_;
      if (rx_pos_ + 5 > rx_len_)
      {
        rx_left_ = 0;
        AtomicBusStats::inc(stats_.rx_errors);
        return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kTransportError, 0 };
      }
      Frame f;
      f.id = (static_cast<uint32_t>(rx_buf_[rx_pos_]) << 24) | (static_cast<uint32_t>(rx_buf_[rx_pos_ + 1]) << 16) |
             (static_cast<uint32_t>(rx_buf_[rx_pos_ + 2]) << 8) | rx_buf_[rx_pos_ + 3];
      const uint8_t len = rx_buf_[rx_pos_ + 4];
      rx_pos_ += 5;
      if ((len & 0x80U) != 0 || len > kMaxDlc || rx_pos_ + len > rx_len_)
      {  // CAN FD (or garbage): not part of this classic-CAN protocol; drop the datagram's rest
        rx_left_ = 0;
        AtomicBusStats::inc(stats_.rx_errors);
        return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kTransportError, 0 };
      }
      f.dlc = len;
      for (uint8_t i = 0; i < len; ++i)
        f.data[i] = rx_buf_[rx_pos_ + i];
      rx_pos_ += len;
      f.timestamp = rx_stamp_;
      if (f.isError())
      {
        if (!options_.error_frames)
          continue;
        AtomicBusStats::inc(stats_.error_frames);
        frame = f;
        return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kBusError, 0 };
      }
      if (!passesFilter(options_.rx_ids, f.id))
        continue;
      AtomicBusStats::inc(stats_.rx_frames);
      frame = f;
      return ReceiveResult{ ReceiveStatus::kFrame, BusEvent::kNone, 0 };
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    short revents = 0;
    const int r = detail::pollIn(fd_, left.count() > 0 ? left : std::chrono::nanoseconds(0), &revents);
    if (r == 0)
      return ReceiveResult{};
    if (r < 0)
    {
      const int err = errno;
      AtomicBusStats::inc(stats_.rx_errors);
      setError("udp bus: poll", err);
      return ReceiveResult{ ReceiveStatus::kError, BusEvent::kTransportError, err };
    }
    sockaddr_in src{};
    socklen_t src_len = sizeof src;
    const ssize_t n = detail::recvStamped(fd_, rx_buf_.data(), rx_buf_.size(), rx_stamp_,
                                          reinterpret_cast<sockaddr*>(&src), &src_len);
    if (n < 0)
    {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK)
        continue;
      if (err == ECONNREFUSED)  // ICMP port unreachable from an earlier send: peer not up yet
        continue;
      AtomicBusStats::inc(stats_.rx_errors);
      setError("udp bus: recvmsg", err);
      return ReceiveResult{ ReceiveStatus::kError, BusEvent::kTransportError, err };
    }
    if (src.sin_addr.s_addr != remote_.sin_addr.s_addr || src.sin_port != remote_.sin_port)
    {  // not our peer: dropped unread, counted, the sender remembered for the report
      AtomicBusStats::inc(stats_.rx_foreign);
      stats_.foreign_peer.store((static_cast<uint64_t>(ntohl(src.sin_addr.s_addr)) << 16) | ntohs(src.sin_port),
                                std::memory_order_relaxed);
      continue;
    }
    if (n < static_cast<ssize_t>(kCannelloniHeaderSize) || rx_buf_[0] != kCannelloniVersion ||
        rx_buf_[1] != kCannelloniOpData)
    {
      AtomicBusStats::inc(stats_.rx_errors);
      return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kTransportError, 0 };
    }
    rx_len_ = static_cast<size_t>(n);
    rx_pos_ = kCannelloniHeaderSize;
    rx_left_ = (static_cast<size_t>(rx_buf_[3]) << 8) | rx_buf_[4];
  }
}

BusStats UdpBus::stats() const
{
  return stats_.snapshot();
}

}  // namespace skater_can
