// BusEvent names, ID filters, and openBus(): the transport chosen by a string parameter.
#include "skater_can/bus.h"

#include <cctype>
#include <stdexcept>

#include "skater_can/loopback_bus.h"
#include "skater_can/protocol.h"
#include "skater_can/socketcan_bus.h"
#include "skater_can/udp_bus.h"

namespace skater_can
{
const char* toString(BusEvent event)
{
  switch (event)
  {
    case BusEvent::kNone:
      return "none";
    case BusEvent::kBusOff:
      return "bus-off";
    case BusEvent::kRestarted:
      return "controller restarted";
    case BusEvent::kErrorPassive:
      return "error passive";
    case BusEvent::kErrorWarning:
      return "error warning";
    case BusEvent::kControllerOverflow:
      return "controller buffer overflow";
    case BusEvent::kTxTimeout:
      return "tx timeout";
    case BusEvent::kLostArbitration:
      return "lost arbitration";
    case BusEvent::kProtocolViolation:
      return "protocol violation";
    case BusEvent::kNoAck:
      return "no ack";
    case BusEvent::kBusError:
      return "bus error";
    case BusEvent::kInterfaceDown:
      return "interface down";
    case BusEvent::kReopened:
      return "reopened";
    case BusEvent::kTransportError:
      return "transport error";
  }
  return "invalid event";
}

// the driver also listens for Commands: none of them is its own (doc/protocol.md "Threat model")
std::vector<uint32_t> driverRxIds()
{
  return { kEmergencyId, kCommandId, kSensorId, kHeartbeatId };
}
std::vector<uint32_t> boxRxIds()
{
  return { kCommandId };
}

bool passesFilter(const std::vector<uint32_t>& rx_ids, uint32_t id)
{
  if (id & kErrFlag)
    return true;
  if (rx_ids.empty())
    return true;
  if (id & (kEffFlag | kRtrFlag))
    return false;
  for (uint32_t want : rx_ids)
    if (want == id)
      return true;
  return false;
}

namespace
{
const char* const kForms = "accepted forms: an interface name such as 'vcan0' or 'socketcan://can0', "
                           "'udp://HOST:PORT[?local=LOCAL_PORT]', 'loopback://NAME'";

[[noreturn]] void badSpec(const std::string& spec, const std::string& why)
{
  throw std::invalid_argument("can bus spec '" + spec + "': " + why + "; " + kForms);
}

uint16_t parsePort(const std::string& spec, const std::string& text, const char* what)
{
  if (text.empty() || text.size() > 5)
    badSpec(spec, std::string(what) + " '" + text + "' is not a port number in [0, 65535]");
  for (char c : text)
    if (!std::isdigit(static_cast<unsigned char>(c)))
      badSpec(spec, std::string(what) + " '" + text + "' is not a port number in [0, 65535]");
  const unsigned long v = std::stoul(text);
  if (v > 65535)
    badSpec(spec, std::string(what) + " " + text + " is outside [0, 65535]");
  return static_cast<uint16_t>(v);
}

bool isInterfaceName(const std::string& s)
{
  if (s.empty() || s.size() > 15)
    return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}
}  // namespace

std::string foreignPeerName(const BusStats& s)
{
  if (s.rx_foreign == 0)
    return "";
  const uint32_t a = s.foreign_addr;
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 0xFF) + "." + std::to_string((a >> 8) & 0xFF) +
         "." + std::to_string(a & 0xFF) + ":" + std::to_string(s.foreign_port);
}

std::unique_ptr<Bus> openBus(const std::string& spec, const BusOptions& options)
{
  const std::string udp = "udp://", loop = "loopback://", sock = "socketcan://";
  if (spec.compare(0, loop.size(), loop) == 0)
  {
    const std::string name = spec.substr(loop.size());
    if (name.empty())
      badSpec(spec, "empty loopback name");
    return LoopbackHub::named(name)->connect(options, spec);
  }
  if (spec.compare(0, udp.size(), udp) == 0)
  {
    std::string rest = spec.substr(udp.size());
    std::string query;
    const size_t q = rest.find('?');
    if (q != std::string::npos)
    {
      query = rest.substr(q + 1);
      rest = rest.substr(0, q);
    }
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      badSpec(spec, "missing HOST:PORT");
    const std::string host = rest.substr(0, colon);
    const uint16_t port = parsePort(spec, rest.substr(colon + 1), "remote port");
    if (port == 0)
      badSpec(spec, "remote port 0 is outside [1, 65535]");
    uint16_t local = port;
    std::string bind_addr;
    size_t pos = 0;
    while (!query.empty() && pos <= query.size())
    {
      const size_t amp = query.find('&', pos);
      const std::string opt = query.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
      if (opt.compare(0, 6, "local=") == 0)
        local = parsePort(spec, opt.substr(6), "local port");
      else if (opt.compare(0, 5, "bind=") == 0 && opt.size() > 5)
        bind_addr = opt.substr(5);
      else
        badSpec(spec, "unknown option '" + opt + "' (only 'local=PORT' and 'bind=ADDRESS')");
      if (amp == std::string::npos)
        break;
      pos = amp + 1;
    }
    if (bind_addr.empty())
      bind_addr = "127.0.0.1";  // loopback unless an address is given explicitly
    return std::make_unique<UdpBus>(host, port, local, options, spec, bind_addr);
  }
  std::string iface = spec;
  if (spec.compare(0, sock.size(), sock) == 0)
    iface = spec.substr(sock.size());
  if (!isInterfaceName(iface))
    badSpec(spec, "not an interface name (1..15 of [A-Za-z0-9_.-])");
  return std::make_unique<SocketCanBus>(iface, options);
}

}  // namespace skater_can
