// poll/recvmsg/SO_TIMESTAMPNS helpers for the socket transports.
#include "os_util.h"

#include <cerrno>
#include <ctime>

namespace skater_can
{
namespace detail
{
int pollIn(int fd, std::chrono::nanoseconds timeout, short* revents)
{
  pollfd p{ fd, POLLIN, 0 };
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  const auto ns = timeout.count() < 0 ? 0 : timeout.count();
  deadline.tv_sec += static_cast<time_t>(ns / 1000000000);
  deadline.tv_nsec += static_cast<long>(ns % 1000000000);
  if (deadline.tv_nsec >= 1000000000)
  {
    deadline.tv_nsec -= 1000000000;
    ++deadline.tv_sec;
  }
  for (;;)
  {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    long long left =
        (static_cast<long long>(deadline.tv_sec) - now.tv_sec) * 1000000000LL + (deadline.tv_nsec - now.tv_nsec);
    if (left < 0)
      left = 0;
    const timespec ts{ static_cast<time_t>(left / 1000000000LL), static_cast<long>(left % 1000000000LL) };
    p.revents = 0;
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno == EINTR)
      continue;
    if (revents)
      *revents = p.revents;
    return r;
  }
}

ssize_t recvStamped(int fd, void* buf, size_t len, std::chrono::nanoseconds& stamp, sockaddr* src, socklen_t* src_len)
{
  iovec iov{ buf, len };
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + 64];
  msghdr msg{};
  msg.msg_name = src;
  msg.msg_namelen = src_len ? *src_len : 0;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  ssize_t n;
  do
    n = recvmsg(fd, &msg, MSG_DONTWAIT);
  while (n < 0 && errno == EINTR);
  if (n < 0)
    return n;
  if (src_len)
    *src_len = msg.msg_namelen;
  stamp = std::chrono::nanoseconds(0);
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
  {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS)
    {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stamp = std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
    }
  }
  return n;
}

std::string errnoText(const char* what, int err)
{
  char buf[128];
  const char* text = strerror_r(err, buf, sizeof buf);  // GNU variant
  return std::string(what) + ": " + text;
}
}  // namespace detail
}  // namespace skater_can
