// DriverConfig: defaults are valid; every bad value stops with the key, the value and the range.
#include "skater_driver/config.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include <cmath>

using namespace skater_driver;

namespace
{
skater_description::Rig model()
{
  return skater_description::loadRig(SKATER_URDF);
}

/// DriverConfig from text values, as a user types them (skater_params::parseStrings).
DriverConfig load(const std::map<std::string, std::string>& kv)
{
  const skater_params::ParamMap m = skater_params::parseStrings(kv);
  return DriverConfig::load(skater_params::ParamReader(m), model());
}

void expectError(const std::map<std::string, std::string>& kv, const std::vector<std::string>& words)
{
  try
  {
    load(kv);
    FAIL() << "accepted";
  }
  catch (const ConfigError& e)
  {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Config, DefaultsAreValidAndUseTheUrdf)
{
  const DriverConfig c = load({});
  EXPECT_NEAR(c.loop.period, 4e-4, 1e-15);
  EXPECT_FALSE(c.loop.lockstep);
  const skater_description::Rig rig = model();
  EXPECT_EQ(c.controller.gains[0].tau_max, rig.limits.at(skater_description::kArm1Joint).effort);
  EXPECT_EQ(c.script.joint[1].upper, rig.limits.at(skater_description::kArm2Joint).upper);
  EXPECT_EQ(c.script.joint[0].lower, rig.limits.at(skater_description::kArm1Joint).lower);
  EXPECT_STREQ(c.controller.gains[0].check(), "");
}

TEST(Config, ValuesAreRead)
{
  const DriverConfig c =
      load({ { "clock", "lockstep" }, { "rate", "1000" }, { "gains/lambda", "25" }, { "bus", "vcan0" } });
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
  expectError({ { "hold/wake_band", "0.0005" } }, { "hold/wake_band", "0.0005", "hold/quiet_band" });
  expectError({ { "hold/damping", "0" } }, { "hold/damping", "0" });
  expectError({ { "hold/settle_time", "0" } }, { "hold/settle_time", "0" });
  expectError({ { "hold/damping", "100" } }, { "hold/damping", "100", "unstable", "filter_hz" });
}

TEST(Config, QuietHoldGainsAcceptedExactlyWhenTheLoopIsStable)
{
  // independent check of the Routh conditions: the roots of
  // s^4 + 2w s^3 + w^2 s^2 + (k w + c w^2) s + k w^2 from the companion matrix
  int n_stable = 0, n_unstable = 0;
  for (double fh : { 2.0, 5.0, 20.0 })
    for (double k : { 1.0, 25.0, 200.0, 1000.0, 3000.0, 20000.0 })
      for (double c : { 0.5, 10.0, 30.0, 60.0, 200.0 })
      {
        if (k > 1e4)
          continue;  // outside the parameter's own range
        const double w = 2.0 * M_PI * fh;
        Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
        m.block<3, 3>(1, 0).setIdentity();
        m(0, 0) = -2.0 * w;
        m(0, 1) = -w * w;
        m(0, 2) = -(k * w + c * w * w);
        m(0, 3) = -k * w * w;
        const double re = Eigen::EigenSolver<Eigen::Matrix4d>(m).eigenvalues().real().maxCoeff();
        if (std::abs(re) < 1e-6 * w)
          continue;  // marginal: either answer is fair
        const std::map<std::string, std::string> kv = { { "hold/filter_hz", std::to_string(fh) },
                                                        { "hold/stiffness", std::to_string(k) },
                                                        { "hold/damping", std::to_string(c) } };
        bool accepted = true;
        try
        {
          load(kv);
        }
        catch (const ConfigError&)
        {
          accepted = false;
        }
        (re < 0.0 ? n_stable : n_unstable)++;
        EXPECT_EQ(accepted, re < 0.0) << "filter " << fh << " Hz, stiffness " << k << ", damping " << c
                                      << ": largest real part " << re;
      }
  EXPECT_GT(n_stable, 10);
  EXPECT_GT(n_unstable, 10);
}

namespace
{
/// YAML scalars under `prefix`, nested maps joined with '/'.
void flattenYaml(const std::string& prefix, const YAML::Node& n, std::map<std::string, std::string>& out)
{
  if (n.IsMap())
    for (const auto& kv : n)
      flattenYaml(prefix.empty() ? kv.first.as<std::string>() : prefix + "/" + kv.first.as<std::string>(), kv.second,
                  out);
  else
    out[prefix] = n.as<std::string>();
}
}  // namespace

TEST(DriverConfig, ShippedYamlIsTheDefaults)
{
  // config/driver.yaml documents the defaults: every key in it must be a driver parameter whose
  // value is what the code uses when the key is unset (the defaults' one home is the config
  // structs; the YAML is checked against them, not copied into them)
  std::map<std::string, std::string> text;
  flattenYaml("", YAML::LoadFile(SKATER_DRIVER_YAML), text);
  ASSERT_GT(text.size(), 50u) << "parsed too little of " << SKATER_DRIVER_YAML;
  const skater_params::ParamMap shipped = skater_params::parseStrings(text), none;
  const skater_params::ParamReader defaults(none);
  DriverConfig::load(defaults, model());
  for (const auto& kv : shipped)
  {
    const auto it = defaults.used().find(kv.first);
    ASSERT_NE(it, defaults.used().end()) << "driver.yaml key '" << kv.first << "' is not a driver parameter";
    const skater_params::ParamValue& d = it->second;
    const skater_params::ParamValue& y = kv.second;
    using T = skater_params::ParamValue::Type;
    if (d.type == T::kDouble || d.type == T::kInt)
    {
      const double dv = d.type == T::kDouble ? d.d : double(d.i);
      ASSERT_TRUE(y.type == T::kDouble || y.type == T::kInt) << kv.first << " in driver.yaml is not a number";
      const double yv = y.type == T::kDouble ? y.d : double(y.i);
      EXPECT_NEAR(yv, dv, 1e-15 * std::abs(dv)) << "driver.yaml " << kv.first << " differs from the default";
    }
    else if (d.type == T::kBool)
    {
      ASSERT_EQ(y.type, T::kBool) << kv.first;
      EXPECT_EQ(y.b, d.b) << "driver.yaml " << kv.first << " differs from the default";
    }
    else
    {
      EXPECT_EQ(y.s, d.s) << "driver.yaml " << kv.first << " differs from the default";
    }
  }
}
