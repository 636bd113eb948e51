// SocketCAN raw-socket transport (see socketcan_bus.h).
#include "skater_can/socketcan_bus.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "os_util.h"

namespace skater_can
{
static_assert(kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG && kErrFlag == CAN_ERR_FLAG, "Frame flags must "
                                                                                                "match <linux/can.h>");

namespace
{
bool isDownErrno(int err)
{
  return err == ENETDOWN || err == ENODEV || err == ENXIO;
}
constexpr size_t kMaxFilters = 64;
}  // namespace

BusEvent classifyErrorFrame(const Frame& f)
{
  const uint32_t cls = f.id & CAN_ERR_MASK;
  if (cls & CAN_ERR_BUSOFF)
    return BusEvent::kBusOff;
  if (cls & CAN_ERR_RESTARTED)
    return BusEvent::kRestarted;
  if (cls & CAN_ERR_CRTL)
  {
    const uint8_t c = f.data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE))
      return BusEvent::kErrorPassive;
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
      return BusEvent::kControllerOverflow;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING))
      return BusEvent::kErrorWarning;
    return BusEvent::kBusError;
  }
  if (cls & CAN_ERR_TX_TIMEOUT)
    return BusEvent::kTxTimeout;
  if (cls & CAN_ERR_ACK)
    return BusEvent::kNoAck;
  if (cls & CAN_ERR_PROT)
    return BusEvent::kProtocolViolation;
  if (cls & CAN_ERR_LOSTARB)
    return BusEvent::kLostArbitration;
  return BusEvent::kBusError;
}

bool socketCanAvailable()
{
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0)
    return false;
  close(fd);
  return true;
}

SocketCanBus::SocketCanBus(const std::string& interface, const BusOptions& options)
  : interface_(interface), options_(options)
{
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw std::invalid_argument("socketcan bus: interface name '" + interface + "' must have 1.." +
                                std::to_string(IFNAMSIZ - 1) + " characters");
  if (options_.rx_ids.size() > kMaxFilters)
    throw std::invalid_argument("socketcan bus: " + std::to_string(options_.rx_ids.size()) +
                                " rx ids exceed the limit of " + std::to_string(kMaxFilters));
  for (uint32_t id : options_.rx_ids)
    if (id > CAN_SFF_MASK)
      throw std::invalid_argument("socketcan bus: rx id " + std::to_string(id) + " exceeds the 11-bit range [0, 2047]");
  const char* what = "";
  const int fd = openSocket(&what);
  if (fd < 0)
    throw std::runtime_error(detail::errnoText(("socketcan bus " + interface_ + ": " + what).c_str(), errno));
  fd_ = fd;
}

SocketCanBus::~SocketCanBus()
{
  const int fd = fd_.exchange(-1);
  if (fd >= 0)
    close(fd);
}

int SocketCanBus::openSocket(const char** what) const
{
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0)
  {
    *what = "socket(PF_CAN, SOCK_RAW, CAN_RAW)";
    return -1;
  }
  auto failed = [&](const char* step) {
    const int err = errno;
    close(fd);
    errno = err;
    *what = step;
    return -1;
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0)
    return failed("SIOCGIFINDEX (no such interface?)");
  if (!options_.rx_ids.empty())
  {
    can_filter filters[kMaxFilters];
    const size_t n = options_.rx_ids.size();
    for (size_t i = 0; i < n; ++i)
    {
      filters[i].can_id = options_.rx_ids[i];
      filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;  // standard data frames only
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(n * sizeof(can_filter))) < 0)
      return failed("setsockopt(CAN_RAW_FILTER)");
  }
  const can_err_mask_t err_mask = options_.error_frames ? CAN_ERR_MASK : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
    return failed("setsockopt(CAN_RAW_ERR_FILTER)");
  const int one = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0)
    return failed("setsockopt(SO_TIMESTAMPNS)");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)
    return failed("bind");
  return fd;
}

void SocketCanBus::setError(const char* what, int err)
{
  std::unique_lock<std::mutex> lock(error_mutex_, std::try_to_lock);
  if (lock.owns_lock())
    last_error_ = detail::errnoText((interface_ + ": " + what).c_str(), err);
}

std::string SocketCanBus::lastError() const
{
  std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

void SocketCanBus::markDown(int err, const char* what)
{
  setError(what, err);
  std::unique_lock<std::mutex> lock(reopen_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || stats_.is_down)
    return;
  stats_.is_down = true;
  next_reopen_ = std::chrono::steady_clock::now() + options_.reopen_interval;
}

bool SocketCanBus::ensureOpen()
{
  if (!stats_.is_down)
    return true;
  std::unique_lock<std::mutex> lock(reopen_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || std::chrono::steady_clock::now() < next_reopen_)
    return !stats_.is_down;
  next_reopen_ = std::chrono::steady_clock::now() + options_.reopen_interval;
  const char* what = "";
  const int fd = openSocket(&what);
  if (fd < 0)
  {
    setError(what, errno);
    return false;
  }
  // The interface may exist but still be down: probe IFF_UP.
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0 || !(ifr.ifr_flags & IFF_UP))
  {
    close(fd);
    return false;
  }
  // Swap the new socket in under the same descriptor number, atomically (dup2), so a
  // concurrent send()/receive() on the other thread never sees a closed or reused fd.
  if (dup2(fd, fd_.load()) < 0)
  {
    setError("dup2", errno);
    close(fd);
    return false;
  }
  close(fd);
  stats_.is_down = false;
  AtomicBusStats::inc(stats_.reopens);
  report_reopen_ = true;
  return true;
}

ssize_t SocketCanBus::writeFrame(int fd, const void* can_frame, size_t size)
{
  return write(fd, can_frame, size);
}

bool SocketCanBus::send(const Frame& frame)
{
  if (frame.dlc > kMaxDlc)
  {
    AtomicBusStats::inc(stats_.tx_errors);
    return false;
  }
  if (!ensureOpen())
  {
    AtomicBusStats::inc(stats_.tx_errors);
    return false;
  }
  can_frame cf{};
  cf.can_id = frame.id;
  cf.can_dlc = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), frame.dlc);
  ssize_t n;
  do
    n = writeFrame(fd_.load(), &cf, sizeof cf);
  while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(sizeof cf))
  {
    AtomicBusStats::inc(stats_.tx_frames);
    return true;
  }
  const int err = n < 0 ? errno : EIO;
  if (err == ENOBUFS || err == EAGAIN)
  {  // TX queue full: drop this frame, the next cycle's frame supersedes it
    AtomicBusStats::inc(stats_.tx_enobufs);
    setError("write", err);
    return false;
  }
  AtomicBusStats::inc(stats_.tx_errors);
  if (isDownErrno(err))
    markDown(err, "write");
  else
    setError("write", err);
  return false;
}

ReceiveResult SocketCanBus::receive(Frame& frame, std::chrono::nanoseconds timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;)
  {
    if (!ensureOpen())
    {
      // Interface gone: wait (bounded by the timeout) for the next reopen attempt.
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0))
        return ReceiveResult{ ReceiveStatus::kError, BusEvent::kInterfaceDown, ENETDOWN };
      std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(10)));
      continue;
    }
    if (report_reopen_.exchange(false))
      return ReceiveResult{ ReceiveStatus::kBusEvent, BusEvent::kReopened, 0 };
    const int fd = fd_.load();
    const auto left = deadline - std::chrono::steady_clock::now();
    short revents = 0;
    const int r = detail::pollIn(fd, left.count() > 0 ? left : std::chrono::nanoseconds(0), &revents);
    if (r == 0)
      return ReceiveResult{};
    if (r < 0)
    {
      const int err = errno;
      AtomicBusStats::inc(stats_.rx_errors);
      setError("poll", err);
      return ReceiveResult{ ReceiveStatus::kError, BusEvent::kTransportError, err };
    }
    can_frame cf{};
    std::chrono::nanoseconds stamp{ 0 };
    const ssize_t n = detail::recvStamped(fd, &cf, sizeof cf, stamp);
    if (n < 0)
    {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK)
        continue;
      AtomicBusStats::inc(stats_.rx_errors);
      if (isDownErrno(err))
      {
        markDown(err, "recvmsg");
        return ReceiveResult{ ReceiveStatus::kError, BusEvent::kInterfaceDown, err };
      }
      setError("recvmsg", err);
      return ReceiveResult{ ReceiveStatus::kError, BusEvent::kTransportError, err };
    }
    if (n != static_cast<ssize_t>(sizeof cf) || cf.can_dlc > kMaxDlc)
    {
      AtomicBusStats::inc(stats_.rx_errors);
      continue;
    }
    Frame f;
    f.id = cf.can_id;
    f.dlc = cf.can_dlc;
    std::memcpy(f.data.data(), cf.data, cf.can_dlc);
    f.timestamp = stamp;  // the kernel's SO_TIMESTAMPNS (0 only if the kernel gave none)
    frame = f;
    if (f.isError())
    {
      AtomicBusStats::inc(stats_.error_frames);
      const BusEvent ev = classifyErrorFrame(f);
      if (ev == BusEvent::kBusOff)
      {
        AtomicBusStats::inc(stats_.bus_off);
        stats_.is_bus_off = true;
      }
      else if (ev == BusEvent::kRestarted)
      {
        AtomicBusStats::inc(stats_.restarts);
        stats_.is_bus_off = false;
      }
      return ReceiveResult{ ReceiveStatus::kBusEvent, ev, 0 };
    }
    AtomicBusStats::inc(stats_.rx_frames);
    return ReceiveResult{ ReceiveStatus::kFrame, BusEvent::kNone, 0 };
  }
}

}  // namespace skater_can
