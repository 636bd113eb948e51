// Internal helpers shared by the socket-based transports: poll with a ns timeout, recvmsg
// with the SO_TIMESTAMPNS control message, errno text.
#pragma once

#include <poll.h>
#include <sys/socket.h>

#include <chrono>
#include <cstring>
#include <string>

namespace skater_can
{
namespace detail
{
/// poll() one fd for POLLIN; returns >0 ready, 0 timeout, <0 error (errno set). EINTR retried
/// with the remaining time.
int pollIn(int fd, std::chrono::nanoseconds timeout, short* revents);

/// recvmsg() into buf, extracting the SO_TIMESTAMPNS stamp (ns since the epoch, 0 if none).
/// Returns bytes read or -1 (errno set). src/src_len optional (datagram sockets).
ssize_t recvStamped(int fd, void* buf, size_t len, std::chrono::nanoseconds& stamp, sockaddr* src = nullptr,
                    socklen_t* src_len = nullptr);

/// "what: strerror(err)".
std::string errnoText(const char* what, int err);
}  // namespace detail
}  // namespace skater_can
