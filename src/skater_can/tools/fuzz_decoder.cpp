// libFuzzer target (clang -fsanitize=fuzzer,address,undefined) on the decoder side of
// skater_can: arbitrary can_id/dlc/payload through every typed decoder and the name-based
// view, plus the cansend/candump text parsers. Properties checked (abort on violation):
// a frame that decodes re-encodes to exactly the same frame; a failed decode leaves the
// output untouched; nothing reads past Frame::data (ASan). Run by scripts/test.d/can_fuzz.sh.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "skater_can/box_protocol.h"
#include "skater_can/candump_log.h"
#include "skater_can/signals.h"

using namespace skater_can;

namespace
{
template <typename T>
void roundTrip(const Frame& f)
{
  T out{};
  const T before = out;
  const Result r = decode(f, out);
  if (!r.ok())
  {
    if (std::memcmp(&before, &out, sizeof(T)) != 0)
      std::abort();  // output changed on error
    (void)r.message();
    return;
  }
  Frame again;
  if (!encode(out, again).ok() || !(again == f))
    std::abort();  // decode/encode not inverse
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if (size < 5)
    return 0;
  Frame f;
  std::memcpy(&f.id, data, 4);
  // Bias towards the protocol's IDs so the decoders get past the id check.
  if ((f.id & 0x3U) != 0)
  {
    static const uint32_t ids[] = { kCommandId, kSensorId, kHeartbeatId, kEmergencyId };
    f.id = ids[(f.id >> 2) & 3U] | (f.id & 0xE0000000U & (f.id << 1));
  }
  f.dlc = data[4];
  if ((f.dlc & 0xF0U) == 0)
    f.dlc &= 0x0F;  // mostly 0..15, sometimes anything up to 255
  const size_t n = size - 5 < 8 ? size - 5 : 8;
  std::memcpy(f.data.data(), data + 5, n);
  roundTrip<CommandFrame>(f);
  roundTrip<SensorFrame>(f);
  roundTrip<Heartbeat>(f);
  roundTrip<Emergency>(f);
  std::string msg;
  SignalMap sigs;
  if (toSignals(f, msg, sigs).ok())
  {
    Frame again;
    if (!fromSignals(msg, sigs, again).ok() || !(again == f))
      std::abort();
  }
  // The protocol state machines take any frame without crashing; a box answer always decodes.
  {
    BoxProtocol box;
    DriverLink link;
    Frame ans;
    if (box.onFrame(f, std::chrono::nanoseconds(0), BoxSample(), ans))
    {
      SensorFrame s;
      if (!decode(ans, s).ok())
        std::abort();
    }
    (void)link.onFrame(f, std::chrono::nanoseconds(0));
  }
  (void)kindOf(f);
  (void)toString(f);
  // Text parsers on the raw bytes.
  const std::string text(reinterpret_cast<const char*>(data), size);
  Frame p;
  if (parseFrame(text, p))
  {
    Frame q;
    if (!parseFrame(toString(p), q) || q.id != p.id || q.dlc != p.dlc || (!p.isRemote() && !(q == p)))
      std::abort();  // printing and re-parsing must be stable
  }
  LogEntry e;
  (void)parseCandumpLine(text, e);
  return 0;
}
