// Codec tests: round trips, bit layout against cantools-encoded golden vectors
// (test/golden_vectors.txt, regenerated and re-checked live by scripts/test.d/can_cantools.sh),
// every error path, sequence arithmetic and encoder unwrapping, and DBC/header consistency.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "skater_can/codec.h"
#include "skater_can/signals.h"

using namespace skater_can;

namespace
{
Frame frameOf(uint32_t id, std::initializer_list<uint8_t> bytes)
{
  Frame f;
  f.id = id;
  for (uint8_t b : bytes)
    f.data[f.dlc++] = b;
  return f;
}
}  // namespace

TEST(Codec, CommandRoundTripAndLayout)
{
  CommandFrame c;
  c.seq = 0x01;
  c.setpoint = { -2047, 205 };
  c.enable = true;
  Frame f;
  ASSERT_TRUE(encode(c, f).ok());
  EXPECT_EQ(f.id, kCommandId);
  EXPECT_EQ(f.dlc, kCommandDlc);
  // cantools encodes Seq=1, Setpoint1=-9.9951171875 V, Setpoint2=1.0 V (-> 205 counts), Enable=1
  // from the DBC as 0101D80C01.
  EXPECT_EQ(toString(f), "100#0101D80C01");
  CommandFrame d;
  ASSERT_TRUE(decode(f, d).ok());
  EXPECT_EQ(d.seq, 1);
  EXPECT_EQ(d.setpoint[0], -2047);
  EXPECT_EQ(d.setpoint[1], 205);
  EXPECT_TRUE(d.enable);
  EXPECT_FALSE(d.estop);
  EXPECT_FALSE(d.clear_fault);
}

TEST(Codec, AllFramesRoundTripExhaustiveFields)
{
  for (int sp = kSetpointMin; sp <= kSetpointMax; sp += 7)
  {
    CommandFrame c;
    c.seq = static_cast<uint8_t>(sp);
    c.setpoint = { static_cast<int16_t>(sp), static_cast<int16_t>(-sp) };
    c.estop = sp & 1;
    c.clear_fault = sp & 2;
    CommandFrame d;
    ASSERT_TRUE(decode(encode(c), d).ok());
    EXPECT_EQ(d.setpoint, c.setpoint);
    EXPECT_EQ(d.estop, c.estop);
    EXPECT_EQ(d.clear_fault, c.clear_fault);
  }
  for (uint32_t v = 0; v <= 65535; v += 13)
  {
    SensorFrame s;
    s.seq_echo = static_cast<uint8_t>(v);
    s.pot = { static_cast<uint16_t>(v % 4096), static_cast<uint16_t>(4095 - v % 4096) };
    s.encoder = static_cast<uint16_t>(v);
    s.motors_enabled = v & 1;
    s.fault_latched = v & 2;
    s.estop_active = v & 4;
    s.seq_anomaly = v & 8;
    s.power_up = v & 16;
    SensorFrame d;
    ASSERT_TRUE(decode(encode(s), d).ok());
    EXPECT_EQ(d.seq_echo, s.seq_echo);
    EXPECT_EQ(d.pot, s.pot);
    EXPECT_EQ(d.encoder, s.encoder);
    EXPECT_EQ(d.motors_enabled, s.motors_enabled);
    EXPECT_EQ(d.fault_latched, s.fault_latched);
    EXPECT_EQ(d.estop_active, s.estop_active);
    EXPECT_EQ(d.seq_anomaly, s.seq_anomaly);
    EXPECT_EQ(d.power_up, s.power_up);
  }
  Heartbeat h;
  h.counter = 200;
  h.fault_flags = fault::kWatchdog | fault::kBusError;
  h.watchdog_100us = 25;
  h.state = BoxState::kFault;
  h.bad_frames = 65535;
  Heartbeat hd;
  ASSERT_TRUE(decode(encode(h), hd).ok());
  EXPECT_EQ(hd.counter, 200);
  EXPECT_EQ(hd.fault_flags, fault::kWatchdog | fault::kBusError);
  EXPECT_EQ(hd.watchdog_100us, 25);
  EXPECT_EQ(hd.state, BoxState::kFault);
  EXPECT_EQ(hd.bad_frames, 65535);
  Emergency e;
  e.code = FaultCode::kBusError;
  e.fault_flags = fault::kDefinedMask;
  e.counter = 255;
  Emergency ed;
  ASSERT_TRUE(decode(encode(e), ed).ok());
  EXPECT_EQ(ed.code, FaultCode::kBusError);
  EXPECT_EQ(ed.fault_flags, fault::kDefinedMask);
  EXPECT_EQ(ed.counter, 255);
}

TEST(Codec, EncodeRangeErrorsNameFieldValueAndLimits)
{
  CommandFrame c;
  c.setpoint[1] = 3000;
  Frame f = frameOf(0x123, { 9 });
  const Result r = encode(c, f);
  EXPECT_EQ(r.code, ErrorCode::kOutOfRange);
  EXPECT_EQ(r.message(), "out of range: CommandFrame.setpoint[1] = 3000, allowed [-2047, 2047]");
  EXPECT_EQ(f.id, 0x123U) << "output changed on error";
  c.setpoint[1] = -2048;
  EXPECT_EQ(encode(c, f).code, ErrorCode::kOutOfRange);
  EXPECT_THROW(encode(c), CodecError);
  try
  {
    encode(c);
  }
  catch (const CodecError& e)
  {
    EXPECT_NE(std::string(e.what()).find("-2048"), std::string::npos);
    EXPECT_EQ(e.result().min, kSetpointMin);
  }

  SensorFrame s;
  s.pot[0] = 4096;
  EXPECT_EQ(encode(s, f).code, ErrorCode::kOutOfRange);
  Heartbeat h;
  h.watchdog_100us = 3;
  EXPECT_EQ(encode(h, f).code, ErrorCode::kOutOfRange);
  h.watchdog_100us = 251;
  EXPECT_EQ(encode(h, f).code, ErrorCode::kOutOfRange);
  h = Heartbeat();
  h.fault_flags = 0x0800;
  EXPECT_EQ(encode(h, f).code, ErrorCode::kOutOfRange);
  h = Heartbeat();
  h.state = static_cast<BoxState>(4);
  EXPECT_EQ(encode(h, f).code, ErrorCode::kOutOfRange);
  h = Heartbeat();
  h.protocol_version = 1;  // version 1 lacks Sensor.PowerUp
  EXPECT_EQ(encode(h, f).code, ErrorCode::kOutOfRange);
  Emergency e;
  e.code = static_cast<FaultCode>(9);
  EXPECT_EQ(encode(e, f).code, ErrorCode::kOutOfRange);
  e = Emergency();
  e.fault_flags = 0xFFFF;
  EXPECT_EQ(encode(e, f).code, ErrorCode::kOutOfRange);
  EXPECT_EQ(f.id, 0x123U);
}

TEST(Codec, DecodeErrorsAreTypedAndLeaveOutputUntouched)
{
  CommandFrame sentinel;
  sentinel.seq = 77;
  CommandFrame out = sentinel;
  const Frame good = encode(CommandFrame());

  Frame f = good;
  f.id = 0x101;
  Result r = decode(f, out);
  EXPECT_EQ(r.code, ErrorCode::kUnknownId);
  EXPECT_EQ(r.value, 0x101);

  f = good;
  f.id |= kEffFlag;
  EXPECT_EQ(decode(f, out).code, ErrorCode::kBadFrameType);
  f = good;
  f.id |= kRtrFlag;
  EXPECT_EQ(decode(f, out).code, ErrorCode::kBadFrameType);
  f = good;
  f.id = kErrFlag | 0x40;
  EXPECT_EQ(decode(f, out).code, ErrorCode::kBadFrameType);

  for (uint8_t dlc : { 0, 4, 6, 8, 9, 15, 255 })
  {
    f = good;
    f.dlc = dlc;
    r = decode(f, out);
    EXPECT_EQ(r.code, ErrorCode::kWrongDlc) << int(dlc);
    EXPECT_EQ(r.value, dlc);
    EXPECT_EQ(r.min, kCommandDlc);
  }
  for (int bit = 35; bit < 40; ++bit)
  {
    f = good;
    f.data[bit / 8] |= static_cast<uint8_t>(1U << (bit % 8));
    r = decode(f, out);
    EXPECT_EQ(r.code, ErrorCode::kReservedBit) << bit;
    EXPECT_EQ(r.value, bit);
  }
  // Raw -2048 (0x800) in Setpoint1 is reserved as out of range.
  f = frameOf(kCommandId, { 0x00, 0x00, 0x08, 0x00, 0x00 });
  r = decode(f, out);
  EXPECT_EQ(r.code, ErrorCode::kOutOfRange);
  EXPECT_STREQ(r.field, "CommandFrame.setpoint[0]");
  EXPECT_EQ(r.value, -2048);
  EXPECT_EQ(out.seq, 77) << "decode changed output on error";

  SensorFrame so;
  f = encode(SensorFrame());
  f.data[6] = 0x20;  // bit 53
  EXPECT_EQ(decode(f, so).code, ErrorCode::kReservedBit);
  f.data[6] = 0x10;  // bit 52 = PowerUp (protocol 2)
  ASSERT_TRUE(decode(f, so).ok());
  EXPECT_TRUE(so.power_up);
  f.dlc = 8;
  EXPECT_EQ(decode(f, so).code, ErrorCode::kWrongDlc);
  EXPECT_EQ(decode(encode(CommandFrame()), so).code, ErrorCode::kUnknownId);

  Heartbeat ho;
  f = encode(Heartbeat());
  f.data[0] = 1;  // a protocol-1 box
  r = decode(f, ho);
  EXPECT_EQ(r.code, ErrorCode::kVersionMismatch);
  EXPECT_EQ(r.value, 1);
  f = encode(Heartbeat());
  f.data[3] |= 0x08;  // bit 27
  EXPECT_EQ(decode(f, ho).code, ErrorCode::kReservedBit);
  f = encode(Heartbeat());
  f.data[5] |= 0x10;  // bit 44
  EXPECT_EQ(decode(f, ho).code, ErrorCode::kReservedBit);
  f = encode(Heartbeat());
  f.data[5] = 4;  // BoxState 4
  EXPECT_EQ(decode(f, ho).code, ErrorCode::kOutOfRange);
  f = encode(Heartbeat());
  f.data[4] = 3;  // watchdog 0.3 ms
  EXPECT_EQ(decode(f, ho).code, ErrorCode::kOutOfRange);
  f.data[4] = 251;
  EXPECT_EQ(decode(f, ho).code, ErrorCode::kOutOfRange);

  Emergency eo;
  f = encode(Emergency());
  f.data[0] = 9;
  EXPECT_EQ(decode(f, eo).code, ErrorCode::kOutOfRange);
  f = encode(Emergency());
  f.data[2] = 0x08;  // bit 19
  EXPECT_EQ(decode(f, eo).code, ErrorCode::kReservedBit);
  f.dlc = 5;
  EXPECT_EQ(decode(f, eo).code, ErrorCode::kWrongDlc);
}

TEST(Codec, KindOfAndMessages)
{
  EXPECT_EQ(kindOf(encode(CommandFrame())), MessageKind::kCommand);
  EXPECT_EQ(kindOf(encode(SensorFrame())), MessageKind::kSensor);
  EXPECT_EQ(kindOf(encode(Heartbeat())), MessageKind::kHeartbeat);
  EXPECT_EQ(kindOf(encode(Emergency())), MessageKind::kEmergency);
  EXPECT_EQ(kindOf(frameOf(0x7FF, {})), MessageKind::kUnknown);
  Frame ext = encode(CommandFrame());
  ext.id |= kEffFlag;
  EXPECT_EQ(kindOf(ext), MessageKind::kUnknown);
  for (int c = 0; c <= static_cast<int>(ErrorCode::kOutOfOrder); ++c)
    EXPECT_STRNE(toString(static_cast<ErrorCode>(c)), "invalid error code");
}

TEST(Sequence, DiffWrapsBothWays)
{
  EXPECT_EQ(seqDiff(255, 0), 1);
  EXPECT_EQ(seqDiff(255, 1), 2);
  EXPECT_EQ(seqDiff(1, 255), -2);
  EXPECT_EQ(seqDiff(0, 127), 127);
  EXPECT_EQ(seqDiff(0, 128), -128);
  EXPECT_EQ(seqDiff(7, 7), 0);
  EXPECT_EQ(seqNext(255), 0);
  for (int a = 0; a < 256; ++a)
    for (int d = -128; d < 128; ++d)
      ASSERT_EQ(seqDiff(static_cast<uint8_t>(a), static_cast<uint8_t>(a + d)), d);
}

TEST(Sequence, TrackerRules)
{
  SequenceTracker t;
  EXPECT_TRUE(t.check(250).ok()) << "first value resynchronises";
  for (int i = 251; i < 256 + 5; ++i)
    ASSERT_TRUE(t.check(static_cast<uint8_t>(i)).ok()) << i;
  EXPECT_EQ(t.last(), 4);
  Result r = t.check(4);
  EXPECT_EQ(r.code, ErrorCode::kRepeated);
  EXPECT_EQ(t.last(), 4);
  r = t.check(2);
  EXPECT_EQ(r.code, ErrorCode::kOutOfOrder);
  EXPECT_EQ(r.min, 5);
  EXPECT_EQ(t.last(), 4) << "rejected values do not move the tracker";
  r = t.check(8);
  EXPECT_EQ(r.code, ErrorCode::kCounterJump);
  EXPECT_EQ(r.value, 8);
  EXPECT_EQ(r.min, 5);
  EXPECT_EQ(t.lastGap(), 3);
  EXPECT_EQ(t.last(), 8) << "a jump is accepted (frames were lost)";
  EXPECT_TRUE(t.check(9).ok());
  EXPECT_EQ(t.lastGap(), 0);
  EXPECT_EQ(t.check(static_cast<uint8_t>(9 + 127)).code, ErrorCode::kCounterJump);
  EXPECT_EQ(t.check(static_cast<uint8_t>(136 + 128)).code, ErrorCode::kOutOfOrder);
  t.reset();
  EXPECT_TRUE(t.check(42).ok());
}

TEST(Encoder, UnwrapsAcrossTheWrapInBothDirections)
{
  EncoderUnwrapper u;
  EXPECT_EQ(u.update(65530), 65530);
  EXPECT_EQ(u.update(4), 65540);      // +10 across the wrap
  EXPECT_EQ(u.update(65534), 65534);  // -6 back across
  // A long ramp at 1000 counts/sample, forward 5 turns of the 16-bit counter, then back.
  int64_t truth = 65534;
  for (int i = 0; i < 400; ++i)
  {
    truth += 1000;
    ASSERT_EQ(u.update(static_cast<uint16_t>(truth & 0xFFFF)), truth);
  }
  for (int i = 0; i < 800; ++i)
  {
    truth -= 777;
    ASSERT_EQ(u.update(static_cast<uint16_t>(truth & 0xFFFF)), truth);
  }
  EXPECT_LT(truth, 0);
  // Largest representable step: +32767 is forward, +32768 is read as -32768.
  const int64_t before = u.count();
  EXPECT_EQ(u.update(static_cast<uint16_t>((truth + 32767) & 0xFFFF)), before + 32767);
  u.reset();
  EXPECT_EQ(u.count(), 0);
  EXPECT_EQ(u.update(100), 100);
}

TEST(Golden, CantoolsEncodedVectorsDecodeAndReencode)
{
  std::ifstream in(SKATER_CAN_GOLDEN);
  ASSERT_TRUE(in) << SKATER_CAN_GOLDEN;
  std::string text;
  int n = 0;
  std::map<std::string, int> per_message;
  while (std::getline(in, text))
  {
    if (text.empty() || text[0] == '#')
      continue;
    std::istringstream is(text);
    std::string msg, hex, kv;
    is >> msg >> hex;
    SignalMap want;
    while (is >> kv)
      want[kv.substr(0, kv.find('='))] = std::stoll(kv.substr(kv.find('=') + 1));
    Frame enc;
    ASSERT_TRUE(fromSignals(msg, want, enc).ok()) << text;
    std::string hex_enc = toString(enc).substr(4);
    EXPECT_EQ(hex_enc, hex) << "C++ encoding differs from cantools for: " << text;
    Frame f = enc;
    for (size_t k = 0; k < hex.size() / 2; ++k)
      f.data[k] = static_cast<uint8_t>(std::stoul(hex.substr(2 * k, 2), nullptr, 16));
    std::string got_msg;
    SignalMap got;
    ASSERT_TRUE(toSignals(f, got_msg, got).ok()) << text;
    EXPECT_EQ(got_msg, msg);
    EXPECT_EQ(got, want) << text;
    ++n;
    ++per_message[msg];
  }
  EXPECT_GT(n, 100);
  EXPECT_EQ(per_message.size(), 4U);
}

TEST(Signals, NameViewRejectsMissingUnknownAndTooWideValues)
{
  SignalMap s = { { "Seq", 1 },    { "Setpoint1", 0 }, { "Setpoint2", 0 },
                  { "Enable", 0 }, { "Estop", 0 },     { "ClearFault", 0 } };
  Frame f;
  ASSERT_TRUE(fromSignals("Command", s, f).ok());
  s["Seq"] = 256;  // would silently wrap to 0 without the width check
  Result r = fromSignals("Command", s, f);
  EXPECT_EQ(r.code, ErrorCode::kOutOfRange);
  EXPECT_STREQ(r.field, "Seq");
  s["Seq"] = 1;
  s["Enable"] = 2;
  EXPECT_EQ(fromSignals("Command", s, f).code, ErrorCode::kOutOfRange);
  s.erase("Enable");
  r = fromSignals("Command", s, f);
  EXPECT_EQ(r.code, ErrorCode::kOutOfRange);
  EXPECT_STREQ(r.field, "Enable");
  s["Enable"] = 0;
  s["Bogus"] = 0;
  r = fromSignals("Command", s, f);
  EXPECT_STREQ(r.field, "Bogus");
  EXPECT_EQ(fromSignals("NoSuchMessage", {}, f).code, ErrorCode::kUnknownId);
  std::string msg;
  SignalMap out;
  Frame unknown;
  unknown.id = 0x555;
  EXPECT_EQ(toSignals(unknown, msg, out).code, ErrorCode::kUnknownId);
  EXPECT_EQ(msg, "");
}

TEST(Dbc, HeaderConstantsMatchTheDbc)
{
  std::ifstream in(SKATER_CAN_DBC);
  ASSERT_TRUE(in) << SKATER_CAN_DBC;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dbc = ss.str();
  const std::map<std::string, std::pair<uint32_t, uint8_t>> want = {
    { "Emergency", { kEmergencyId, kEmergencyDlc } },
    { "Command", { kCommandId, kCommandDlc } },
    { "Sensor", { kSensorId, kSensorDlc } },
    { "Heartbeat", { kHeartbeatId, kHeartbeatDlc } },
  };
  std::regex bo(R"(BO_ (\d+) (\w+): (\d+) )");
  int found = 0;
  for (auto it = std::sregex_iterator(dbc.begin(), dbc.end(), bo); it != std::sregex_iterator(); ++it)
  {
    const std::string name = (*it)[2];
    ASSERT_TRUE(want.count(name)) << "DBC message not in protocol.h: " << name;
    EXPECT_EQ(std::stoul((*it)[1]), want.at(name).first) << name;
    EXPECT_EQ(std::stoul((*it)[3]), want.at(name).second) << name;
    ++found;
  }
  EXPECT_EQ(found, 4);
  EXPECT_NE(dbc.find("BA_ \"ProtocolVersion\" " + std::to_string(kProtocolVersion) + ";"), std::string::npos);
  EXPECT_NE(dbc.find("BA_ \"GenMsgCycleTime\" BO_ 256 0.4;"), std::string::npos);
  EXPECT_NE(dbc.find("BA_ \"GenMsgCycleTime\" BO_ 1792 " + std::to_string(kHeartbeatPeriodMs) + ";"),
            std::string::npos);
  EXPECT_NE(dbc.find("BA_ \"GenMsgDelayTime\" BO_ 128 " + std::to_string(kEmergencyInhibitMs) + ";"),
            std::string::npos);
}

TEST(Frame, TextFormRoundTrips)
{
  Frame f;
  ASSERT_TRUE(parseFrame("100#0101D80C01", f));
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_EQ(f.dlc, 5);
  EXPECT_EQ(toString(f), "100#0101D80C01");
  ASSERT_TRUE(parseFrame("1F334455#11.22", f));
  EXPECT_EQ(f.id, 0x1F334455U | kEffFlag);
  EXPECT_EQ(toString(f), "1F334455#1122");
  ASSERT_TRUE(parseFrame("20000040#0000000000000000", f));
  EXPECT_TRUE(f.isError());
  EXPECT_FALSE(f.isExtended());
  ASSERT_TRUE(parseFrame("123#R", f));
  EXPECT_TRUE(f.isRemote());
  EXPECT_EQ(toString(f), "123#R");
  ASSERT_TRUE(parseFrame("610#R1", f));  // found by the fuzzer: the RTR length must survive printing
  EXPECT_EQ(f.dlc, 1);
  EXPECT_EQ(toString(f), "610#R1");
  ASSERT_TRUE(parseFrame("7FF#", f));
  EXPECT_EQ(f.dlc, 0);
  const Frame keep = f;
  for (const char* bad : { "", "800#00", "12#00", "123#0", "123#GG", "123#000102030405060708", "123:00", "xyz#00" })
  {
    EXPECT_FALSE(parseFrame(bad, f)) << bad;
    EXPECT_EQ(f, keep);
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
