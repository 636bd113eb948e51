// The sim node's parameters (ROS-free loader): defaults, overrides, and refusal naming the key
// for an out-of-range value, an unknown key, a wrong type, a bad mode/clock/inertia.
#include <gtest/gtest.h>

#include "skater_sim/node_config.h"

namespace sd = skater_description;
using skater_sim::loadNodeConfig;
using skater_sim::ParamMap;
using skater_sim::ParamValue;

namespace
{
const sd::Rig& rig()
{
  static const sd::Rig r = sd::loadRig(SKATER_URDF);
  return r;
}

std::string refusal(const ParamMap& p)
{
  try
  {
    loadNodeConfig(p, rig());
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(NodeConfig, DefaultsAreTheRigInLockstepOverUdp)
{
  const auto c = loadNodeConfig({}, rig());
  EXPECT_EQ(c.mode, "rig");
  EXPECT_TRUE(c.box.lockstep);
  EXPECT_EQ(c.physics.free_joint.coulomb_torque, rig().free_joint.friction);
  EXPECT_EQ(c.transport.rfind("udp://", 0), 0u);
  EXPECT_FALSE(c.publish_tf);
}

TEST(NodeConfig, OverridesApply)
{
  ParamMap p;
  p["mode"] = ParamValue::ofString("memo-ideal");
  p["clock"] = ParamValue::ofString("realtime");
  p["seed"] = ParamValue::ofInt(99);
  p["physics/free_joint/tether_stiffness"] = ParamValue::ofDouble(2e-5);
  p["physics/substeps"] = ParamValue::ofInt(8);
  p["physics/stops/enabled"] = ParamValue::ofBool(false);
  p["sensors/pot2/noise_counts"] = ParamValue::ofDouble(1.5);
  p["watchdog_ms"] = ParamValue::ofDouble(5.0);
  p["initial/psi1"] = ParamValue::ofDouble(1.0);
  const auto c = loadNodeConfig(p, rig());
  EXPECT_FALSE(c.box.lockstep);
  EXPECT_EQ(c.box.seed, 99u);
  EXPECT_EQ(c.physics.free_joint.tether_stiffness, 2e-5);
  EXPECT_EQ(c.physics.free_joint.coulomb_torque, 0.0);
  EXPECT_EQ(c.physics.substeps, 8);
  EXPECT_FALSE(c.physics.stops.enabled);
  EXPECT_EQ(c.box.pots[1].noise_counts, 1.5);
  EXPECT_EQ(c.box.watchdog_100us, 50);
  EXPECT_EQ(c.initial_q(1), 1.0);
}

TEST(NodeConfig, RefusesNamingTheKey)
{
  const std::vector<std::pair<ParamMap, std::string>> cases = {
    { { { "mode", ParamValue::ofString("ideal") } }, "~mode" },
    { { { "clock", ParamValue::ofString("fast") } }, "~clock" },
    { { { "inertia", ParamValue::ofString("floating") } }, "~inertia" },
    { { { "physics/substeps", ParamValue::ofInt(2) } }, "'~physics/substeps'" },
    { { { "physics/motor/resistance", ParamValue::ofDouble(-1) } }, "'~physics/motor/resistance'" },
    { { { "physics/motor/resistanse", ParamValue::ofDouble(1) } }, "~physics/motor/resistanse" },
    { { { "physics/free_joint/tilt_angle", ParamValue::ofString("x") } }, "~physics/free_joint/tilt_angle" },
    { { { "sensors/pot1/gain_error", ParamValue::ofDouble(0.5) } }, "'~sensors/pot1/gain_error'" },
    { { { "sensors/pot3/gain_error", ParamValue::ofDouble(0.0) } }, "~sensors/pot3/gain_error" },
    { { { "watchdog_ms", ParamValue::ofDouble(100.0) } }, "~watchdog_ms" },
    { { { "initial/psi2", ParamValue::ofDouble(0.1) } }, "psi2" },
    { { { "ground_truth_rate", ParamValue::ofDouble(0.0) } }, "~ground_truth_rate" },
    { { { "transprot", ParamValue::ofString("vcan0") } }, "~transprot" },
  };
  for (const auto& c : cases)
  {
    const std::string msg = refusal(c.first);
    EXPECT_NE(msg, "") << c.second << " accepted";
    EXPECT_NE(msg.find(c.second), std::string::npos) << "message '" << msg << "' does not name " << c.second;
  }
}

TEST(NodeConfig, PhysicsOptionsByName)
{
  auto c = skater_sim::rigConfig(rig());
  skater_sim::setPhysicsOption(c, "free_joint/coulomb_torque", 1e-3);
  EXPECT_EQ(c.free_joint.coulomb_torque, 1e-3);
  EXPECT_THROW(skater_sim::setPhysicsOption(c, "free_joint/colomb", 1.0), std::invalid_argument);
  EXPECT_THROW(skater_sim::setPhysicsOption(c, "substeps", 4.5), std::invalid_argument);
  EXPECT_GE(skater_sim::physicsOptionNames().size(), 20u);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
