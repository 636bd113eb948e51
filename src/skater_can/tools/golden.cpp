// Golden-vector tool for the cantools cross-check (scripts/cantools_crosscheck.py).
//   skater_can_golden emit        prints C++-encoded vectors: every signal at its raw min,
//                                 max and interior values, one line per frame:
//                                 "<Message> <HEX payload> <Signal>=<raw> ..."
//   skater_can_golden check FILE  reads such lines (e.g. encoded by cantools), decodes each
//                                 payload with the C++ codec and compares the signals, and
//                                 encodes the signals and compares the bytes. Exit 1 on any
//                                 mismatch, printing each.
//   skater_can_golden log IFACE   prints the emitted vectors as a candump log (CandumpWriter),
//                                 for cantools' log reader.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "skater_can/candump_log.h"
#include "skater_can/signals.h"

using skater_can::Frame;
using skater_can::SignalMap;

namespace
{
struct Sig
{
  const char* name;
  int64_t min, max;
};
struct Msg
{
  const char* name;
  std::vector<Sig> sigs;
};

// Raw ranges, from dbc/skater_box.dbc (physical range / factor).
const std::vector<Msg> kMessages = {
  { "Command",
    { { "Seq", 0, 255 },
      { "Setpoint1", -2047, 2047 },
      { "Setpoint2", -2047, 2047 },
      { "Enable", 0, 1 },
      { "Estop", 0, 1 },
      { "ClearFault", 0, 1 } } },
  { "Sensor",
    { { "SeqEcho", 0, 255 },
      { "Pot1", 0, 4095 },
      { "Pot2", 0, 4095 },
      { "Encoder", 0, 65535 },
      { "MotorsEnabled", 0, 1 },
      { "FaultLatched", 0, 1 },
      { "EstopActive", 0, 1 },
      { "SeqAnomaly", 0, 1 },
      { "PowerUp", 0, 1 } } },
  { "Heartbeat",
    { { "ProtocolVersion", 2, 2 },
      { "Counter", 0, 255 },
      { "FaultFlags", 0, 2047 },
      { "WatchdogTimeout", 4, 250 },
      { "BoxState", 0, 3 },
      { "BadFrames", 0, 65535 } } },
  { "Emergency", { { "FaultCode", 0, 8 }, { "FaultFlags", 0, 2047 }, { "Counter", 0, 255 } } },
};

std::string hex(const Frame& f)
{
  std::string s;
  char b[3];
  for (int i = 0; i < f.dlc; ++i)
  {
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    s += b;
  }
  return s;
}

std::string line(const std::string& msg, const Frame& f, const SignalMap& s)
{
  std::string out = msg + " " + hex(f);
  for (const auto& kv : s)
    out += " " + kv.first + "=" + std::to_string(kv.second);
  return out;
}

int emit(skater_can::CandumpWriter* log = nullptr)
{
  int stamp = 0;
  for (const Msg& m : kMessages)
  {
    for (size_t i = 0; i < m.sigs.size(); ++i)
    {
      const Sig& sig = m.sigs[i];
      const int64_t span = sig.max - sig.min;
      std::vector<int64_t> values = { sig.min, sig.max, sig.min + span / 3, sig.min + (2 * span) / 3,
                                      sig.min + span / 2 };
      if (sig.min < 0)
        values.push_back(0);
      for (int64_t v : values)
      {
        SignalMap s;
        for (size_t j = 0; j < m.sigs.size(); ++j)  // others: a non-trivial interior pattern
        {
          const Sig& o = m.sigs[j];
          if (j == i)
            s[o.name] = v;
          else if (o.max - o.min == 1)  // flags alternate, so set bits sit next to other signals
            s[o.name] = o.min + static_cast<int64_t>((i + j + static_cast<size_t>(v & 1)) % 2);
          else
            s[o.name] =
                o.min + ((o.max - o.min) * static_cast<int64_t>(j + 1)) / static_cast<int64_t>(m.sigs.size() + 1);
        }
        Frame f;
        const auto r = skater_can::fromSignals(m.name, s, f);
        if (!r.ok())
        {
          std::cerr << "emit: " << m.name << ": " << r.message() << "\n";
          return 1;
        }
        if (log)
        {
          f.timestamp = std::chrono::seconds(1700000000) + std::chrono::microseconds(400 * ++stamp);
          log->write(f);
        }
        else
          std::cout << line(m.name, f, s) << "\n";
      }
    }
  }
  return 0;
}

int check(const char* path)
{
  std::ifstream in(path);
  if (!in)
  {
    std::cerr << "check: cannot open " << path << "\n";
    return 2;
  }
  std::string text;
  int n = 0, bad = 0;
  while (std::getline(in, text))
  {
    if (text.empty() || text[0] == '#')
      continue;
    ++n;
    std::istringstream is(text);
    std::string msg, hexdata, kv;
    is >> msg >> hexdata;
    SignalMap want;
    while (is >> kv)
    {
      const size_t eq = kv.find('=');
      want[kv.substr(0, eq)] = std::stoll(kv.substr(eq + 1));
    }
    Frame f;
    const std::string ids[] = { "Command", "Sensor", "Heartbeat", "Emergency" };
    const uint32_t idv[] = { skater_can::kCommandId, skater_can::kSensorId, skater_can::kHeartbeatId,
                             skater_can::kEmergencyId };
    for (int k = 0; k < 4; ++k)
      if (msg == ids[k])
        f.id = idv[k];
    f.dlc = static_cast<uint8_t>(hexdata.size() / 2);
    for (size_t k = 0; k < f.dlc && k < 8; ++k)
      f.data[k] = static_cast<uint8_t>(std::stoul(hexdata.substr(2 * k, 2), nullptr, 16));
    std::string got_msg;
    SignalMap got;
    const auto rd = skater_can::toSignals(f, got_msg, got);
    if (!rd.ok() || got_msg != msg || got != want)
    {
      ++bad;
      std::cout << "DECODE MISMATCH: " << text << "\n  C++ got: " << (rd.ok() ? line(got_msg, f, got) : rd.message())
                << "\n";
    }
    Frame enc;
    const auto re = skater_can::fromSignals(msg, want, enc);
    if (!re.ok() || !(enc == f))
    {
      ++bad;
      std::cout << "ENCODE MISMATCH: " << text << "\n  C++ encodes: " << (re.ok() ? hex(enc) : re.message()) << "\n";
    }
  }
  std::cout << "checked " << n << " vectors, " << bad << " mismatches\n";
  return (bad == 0 && n > 0) ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv)
{
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "emit")
    return emit();
  if (cmd == "log" && argc > 2)
  {
    skater_can::CandumpWriter w(std::cout, argv[2]);
    return emit(&w);
  }
  if (cmd == "check" && argc > 2)
    return check(argv[2]);
  std::cerr << "usage: skater_can_golden emit | check FILE | log IFACE\n";
  return 2;
}
