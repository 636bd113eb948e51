// Benchmark (prints figures; not a test): codec encode+decode time per frame, and for each
// transport the command->sensor round-trip latency (p50/p99/max) and the sustained
// ping-pong rate between two processes (loopback: two threads, it is in-process only).
//   skater_can_bench [--round-trips N] [--codec-frames N] [TRANSPORT...]
// TRANSPORT: "loopback", "udp", or a SocketCAN interface such as "vcan0". Default:
// "loopback udp" plus "vcan0" when this kernel has it. Say where you ran it (host or VM).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "skater_can/codec.h"
#include "skater_can/loopback_bus.h"
#include "skater_can/socketcan_bus.h"

using namespace skater_can;
using Clock = std::chrono::steady_clock;

namespace
{
constexpr uint32_t kStopId = 0x7FF;

volatile uint64_t g_sink = 0;

void benchCodec(long frames)
{
  std::vector<double> runs;
  for (int rep = 0; rep < 5; ++rep)
  {
    CommandFrame c;
    SensorFrame s;
    const auto t0 = Clock::now();
    uint64_t acc = 0;
    for (long i = 0; i < frames; ++i)
    {
      c.seq = static_cast<uint8_t>(i);
      c.setpoint[0] = static_cast<int16_t>((i & 2047) - 1024);
      Frame f;
      encode(c, f);
      CommandFrame d;
      decode(f, d);
      s.seq_echo = d.seq;
      s.encoder = static_cast<uint16_t>(i);
      s.pot[0] = static_cast<uint16_t>(i & 4095);
      encode(s, f);
      SensorFrame e;
      decode(f, e);
      acc += e.encoder + static_cast<uint64_t>(d.setpoint[0]);
    }
    g_sink = g_sink + acc;
    runs.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (2.0 * frames));
  }
  std::sort(runs.begin(), runs.end());
  std::printf("codec: encode+decode per frame (Command and Sensor alternating), %ld frames x 5 runs: "
              "median %.1f ns, min %.1f ns, max %.1f ns\n",
              2 * frames, runs[2], runs[0], runs[4]);
}

/// The box side: answers every Command with a Sensor (seq echoed) until the stop frame.
void boxLoop(Bus& bus)
{
  Frame f;
  CommandFrame c;
  SensorFrame s;
  for (;;)
  {
    const ReceiveResult r = bus.receive(f, std::chrono::seconds(5));
    if (r.status == ReceiveStatus::kTimeout)
      return;
    if (!r.ok())
      continue;
    if (f.id == kStopId)
      return;
    if (!decode(f, c).ok())
      continue;
    s.seq_echo = c.seq;
    s.encoder = static_cast<uint16_t>(s.encoder + 1);
    Frame out;
    encode(s, out);
    while (!bus.send(out))
      std::this_thread::yield();
  }
}

/// The driver side: N command -> sensor round trips, one at a time.
void driverLoop(Bus& bus, const std::string& label, long n)
{
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  CommandFrame c;
  Frame f, in;
  SensorFrame s;
  long lost = 0;
  // Warm-up (also waits for the peer to come up).
  for (int i = 0; i < 200; ++i)
  {
    c.seq = static_cast<uint8_t>(c.seq + 1);
    encode(c, f);
    bus.send(f);
    while (bus.receive(in, std::chrono::milliseconds(200)).ok())
      if (decode(in, s).ok() && s.seq_echo == c.seq)
        break;
  }
  const auto t_start = Clock::now();
  for (long i = 0; i < n; ++i)
  {
    c.seq = static_cast<uint8_t>(c.seq + 1);
    encode(c, f);
    const auto t0 = Clock::now();
    if (!bus.send(f))
    {
      ++lost;
      continue;
    }
    bool got = false;
    for (;;)
    {
      const ReceiveResult r = bus.receive(in, std::chrono::milliseconds(500));
      if (r.status == ReceiveStatus::kTimeout)
        break;
      if (r.ok() && decode(in, s).ok() && s.seq_echo == c.seq)
      {
        got = true;
        break;
      }
    }
    if (!got)
    {
      ++lost;
      continue;
    }
    rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t_start).count();
  Frame stop;
  stop.id = kStopId;
  bus.send(stop);
  if (rtt.empty())
  {
    std::printf("%s: no round trip completed (%ld lost)\n", label.c_str(), lost);
    return;
  }
  std::sort(rtt.begin(), rtt.end());
  auto pct = [&](double p) { return rtt[std::min(rtt.size() - 1, static_cast<size_t>(p * (rtt.size() - 1)))]; };
  std::printf("%s: %zu round trips (%ld lost): RTT p50 %.1f us, p99 %.1f us, max %.1f us; "
              "ping-pong %.0f round trips/s = %.0f frames/s\n",
              label.c_str(), rtt.size(), lost, pct(0.5), pct(0.99), rtt.back(), rtt.size() / secs,
              2.0 * rtt.size() / secs);
}

void benchLoopback(long n)
{
  auto hub = std::make_shared<LoopbackHub>();
  auto box = hub->connect();
  auto drv = hub->connect();
  std::thread t([&] { boxLoop(*box); });
  driverLoop(*drv, "loopback (in-process, 2 threads)", n);
  t.join();
}

/// Forks the box process on `box_spec`, runs the driver on `driver_spec`.
void benchTwoProcesses(const std::string& label, const std::string& driver_spec, const std::string& box_spec, long n)
{
  BusOptions bo;
  bo.rx_ids = boxRxIds();
  BusOptions dopt;
  dopt.rx_ids = driverRxIds();
  dopt.rx_ids.push_back(kStopId);
  bo.rx_ids.push_back(kStopId);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0)
  {
    try
    {
      auto bus = openBus(box_spec, bo);
      boxLoop(*bus);
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "box process: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  try
  {
    auto bus = openBus(driver_spec, dopt);
    driverLoop(*bus, label, n);
  }
  catch (const std::exception& e)
  {
    std::printf("%s: cannot open: %s\n", label.c_str(), e.what());
    kill(pid, SIGTERM);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}
}  // namespace

int main(int argc, char** argv)
{
  long round_trips = 20000;
  long codec_frames = 2000000;
  std::vector<std::string> transports;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--round-trips" && i + 1 < argc)
      round_trips = std::stol(argv[++i]);
    else if (a == "--codec-frames" && i + 1 < argc)
      codec_frames = std::stol(argv[++i]);
    else if (a == "-h" || a == "--help")
    {
      std::printf("usage: skater_can_bench [--round-trips N] [--codec-frames N] [loopback|udp|IFACE ...]\n");
      return 0;
    }
    else
      transports.push_back(a);
  }
  if (transports.empty())
  {
    transports = { "loopback", "udp" };
    if (socketCanAvailable())
      transports.push_back("vcan0");
  }
  std::string cpu = "?";
  if (FILE* f = std::fopen("/proc/cpuinfo", "r"))
  {
    char line[256];
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, "model name", 10) == 0)
      {
        cpu = std::strchr(line, ':') ? std::strchr(line, ':') + 2 : line;
        cpu.erase(cpu.find_last_not_of("\n") + 1);
        break;
      }
    std::fclose(f);
  }
  std::printf("skater_can_bench: cpu \"%s\", %u threads, PF_CAN %s (a qemu guest shows a Nehalem-class "
              "cpu)\n",
              cpu.c_str(), std::thread::hardware_concurrency(), socketCanAvailable() ? "yes" : "no");
  benchCodec(codec_frames);
  for (const std::string& t : transports)
  {
    if (t == "loopback")
      benchLoopback(round_trips);
    else if (t == "udp")
      benchTwoProcesses("udp/cannelloni 127.0.0.1 (2 processes)", "udp://127.0.0.1:20101?local=20100",
                        "udp://127.0.0.1:20100?local=20101", round_trips);
    else
      benchTwoProcesses("socketcan " + t + " (2 processes)", t, t, round_trips);
  }
  return 0;
}
