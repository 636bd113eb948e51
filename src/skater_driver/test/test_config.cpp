// DriverConfig: defaults are valid; every bad value stops with the key, the value and the range.
#include "skater_driver/config.h"

#include <gtest/gtest.h>

using namespace skater_driver;

namespace
{
RigModel model() { return RigModel::fromUrdfFile(SKATER_URDF); }

void expectError(const std::map<std::string, std::string>& kv, const std::vector<std::string>& words)
{
  MapParamSource p;
  p.values = kv;
  try
  {
    DriverConfig::load(p, model());
    FAIL() << "accepted";
  }
  catch (const ConfigError& e)
  {
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Config, DefaultsAreValidAndUseTheUrdf)
{
  MapParamSource p;
  const DriverConfig c = DriverConfig::load(p, model());
  EXPECT_NEAR(c.loop.period, 4e-4, 1e-15);
  EXPECT_FALSE(c.loop.lockstep);
  EXPECT_DOUBLE_EQ(c.controller.gains[0].tau_max, 0.6);  // URDF effort
  EXPECT_DOUBLE_EQ(c.script.joint[1].upper, 5.370);
  EXPECT_DOUBLE_EQ(c.controller.safety.lower[0], 0.848);
  EXPECT_STREQ(c.controller.gains[0].check(), "");
}

TEST(Config, ValuesAreRead)
{
  MapParamSource p;
  p.values = { { "clock", "lockstep" }, { "rate", "1000" }, { "gains/lambda", "25" }, { "bus", "vcan0" } };
  const DriverConfig c = DriverConfig::load(p, model());
  EXPECT_TRUE(c.loop.lockstep);
  EXPECT_NEAR(c.loop.period, 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(c.controller.gains[1].lambda, 25.0);
  EXPECT_EQ(c.bus, "vcan0");
}

TEST(Config, BadValuesNameKeyValueAndRange)
{
  expectError({ { "rate", "50" } }, { "'rate'", "50", "[100, 10000]" });
  expectError({ { "gains/phi", "-1" } }, { "gains/phi", "-1" });
  expectError({ { "gains/tau_max", "0.9" } }, { "gains/tau_max", "0.9", "0.6", "URDF effort" });
  expectError({ { "clock", "fast" } }, { "'clock'", "fast", "realtime", "lockstep" });
  expectError({ { "safety/max_missed_frames", "-2" } }, { "safety/max_missed_frames", "-2" });
  expectError({ { "script/position_margin", "0.001" } }, { "script/position_margin", "safety/limit_margin" });
  expectError({ { "script/max_velocity", "20" } }, { "script/max_velocity", "URDF velocity" });
  expectError({ { "rt_priority", "120" } }, { "rt_priority", "120", "[1, 99]" });
  expectError({ { "bus", "" } }, { "'bus'", "empty" });
  expectError({ { "pot/gain", "0" } }, { "pot/gain" });
  expectError({ { "rate", "fast" } }, { "'rate'", "not a number" });
  expectError({ { "calibration/samples", "100000" } }, { "calibration/samples" });
}
