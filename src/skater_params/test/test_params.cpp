// ParamReader: defaults, conversions, ranges, and messages naming the resolved key and value.
#include "skater_params/params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace skater_params;

namespace
{
std::string refusal(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const ParamError& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ParamReader, DefaultsWhenUnsetValuesWhenSet)
{
  const ParamMap m = parseStrings({ { "a", "2.5" }, { "n", "7" }, { "on", "true" }, { "s", "vcan0" } });
  const ParamReader r(m, "/node/");
  EXPECT_EQ(r.real("a", 1.0, 0.0, 10.0), 2.5);
  EXPECT_EQ(r.real("unset", 1.0, 0.0, 10.0), 1.0);
  EXPECT_EQ(r.real("n", 0.0, 0.0, 10.0), 7.0);  // an int is a number
  EXPECT_EQ(r.integer("n", 0, 0, 10), 7);
  EXPECT_TRUE(r.boolean("on", false));
  EXPECT_EQ(r.str("s", ""), "vcan0");
  EXPECT_EQ(r.str("unset", "udp"), "udp");
}

TEST(ParamReader, RefusalsNameTheResolvedKeyTheValueAndTheRange)
{
  const ParamMap m = parseStrings({ { "rate", "50" }, { "x", "abc" }, { "k", "2.5" }, { "b", "3" } });
  const ParamReader r(m, "/skater_driver/");
  std::string e = refusal([&] { r.real("rate", 2500, 100, 10000, "Hz"); });
  EXPECT_NE(e.find("'/skater_driver/rate' = 50 outside the allowed range [100, 10000] Hz"), std::string::npos) << e;
  e = refusal([&] { r.real("x", 0, 0, 1); });
  EXPECT_NE(e.find("'/skater_driver/x' = 'abc' is not a number"), std::string::npos) << e;
  e = refusal([&] { r.integer("k", 0, 0, 10); });
  EXPECT_NE(e.find("'/skater_driver/k' = 2.5 is not an integer"), std::string::npos) << e;
  e = refusal([&] { r.boolean("b", false); });
  EXPECT_NE(e.find("'/skater_driver/b' = 3 is not a boolean"), std::string::npos) << e;
  e = refusal([&] { r.str("k", ""); });
  EXPECT_NE(e.find("'/skater_driver/k' = 2.5 is not a string"), std::string::npos) << e;
  // a default outside the range is refused too (a bad default is a bug, caught at start-up)
  EXPECT_NE(refusal([&] { r.real("unset", -1, 0, 1); }), "");
  EXPECT_NE(refusal([&] { r.real("unset", std::nan(""), 0, 1); }), "");
}

TEST(ParamReader, RecordsEveryKeyReadWithTheValueUsed)
{
  const ParamMap m = parseStrings({ { "a", "2.5" } });
  const ParamReader r(m);
  r.real("a", 1.0, 0.0, 10.0);
  r.integer("n", 4, 0, 10);
  r.str("s", "udp");
  ASSERT_EQ(r.used().size(), 3u);
  EXPECT_EQ(r.used().at("a").d, 2.5);
  EXPECT_EQ(r.used().at("n").i, 4);
  EXPECT_EQ(r.used().at("s").s, "udp");
}

TEST(ParseStrings, TypesAsAUserTypesThem)
{
  const ParamMap m = parseStrings({ { "i", "-3" }, { "d", "1e-5" }, { "t", "false" }, { "s", "1.2.3" }, { "e", "" } });
  EXPECT_EQ(m.at("i").type, ParamValue::Type::kInt);
  EXPECT_EQ(m.at("i").i, -3);
  EXPECT_EQ(m.at("d").type, ParamValue::Type::kDouble);
  EXPECT_EQ(m.at("d").d, 1e-5);
  EXPECT_EQ(m.at("t").type, ParamValue::Type::kBool);
  EXPECT_EQ(m.at("s").type, ParamValue::Type::kString);
  EXPECT_EQ(m.at("e").type, ParamValue::Type::kString);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
