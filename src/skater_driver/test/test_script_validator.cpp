// Script validator: a good script passes (joints reordered); every rejection names the sample
// or knot and the limit.
#include "script_limits_fixture.h"

#include <gtest/gtest.h>

#include "skater_driver/script_validator.h"

#include <cmath>

using namespace skater_driver;

namespace
{
ScriptLimits limits()
{
  return test::scriptLimits();
}

Script good()
{
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  for (int i = 0; i <= 20; ++i)
  {
    const double t = 0.1 * i;
    s.times.push_back(t);
    s.positions.push_back({ 2.0 + 0.5 * std::sin(M_PI * t), 3.0 - 0.5 * std::sin(M_PI * t) });
  }
  return s;
}

const std::array<double, 2> kAt{ { 2.0, 3.0 } };

void expectReject(const Script& s, const std::vector<std::string>& words, const std::array<double, 2>& at = kAt,
                  double max_acceleration = 60.0)
{
  ScriptLimits l = limits();
  l.max_acceleration = max_acceleration;
  const ValidationResult r = validateScript(s, l, at);
  EXPECT_FALSE(r.ok);
  for (const auto& w : words)
    EXPECT_NE(r.error.find(w), std::string::npos) << "'" << w << "' not in: " << r.error;
}
}  // namespace

TEST(ScriptValidator, AcceptsGoodScriptAndReorders)
{
  ValidationResult r = validateScript(good(), limits(), kAt);
  ASSERT_TRUE(r.ok) << r.error;
  Script s = good();
  std::swap(s.joint_names[0], s.joint_names[1]);
  for (auto& p : s.positions)
    std::swap(p[0], p[1]);
  r = validateScript(s, limits(), kAt);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.normalized.joint_names[0], "arm1_joint");
  EXPECT_DOUBLE_EQ(r.normalized.positions[5][0], good().positions[5][0]);
}

TEST(ScriptValidator, JointNames)
{
  Script s = good();
  s.joint_names[1] = "free_joint";
  expectReject(s, { "joint_names[1]", "free_joint" });
  s = good();
  s.joint_names[1] = "arm1_joint";
  expectReject(s, { "appears twice" });
  s = good();
  s.joint_names.pop_back();
  expectReject(s, { "joint_names has 1" });
}

TEST(ScriptValidator, FiniteValuesAndShapes)
{
  Script s = good();
  s.positions[7][1] = std::nan("");
  expectReject(s, { "positions[7][1]", "not finite" });
  s = good();
  s.velocities.assign(s.times.size(), { 0.0, 0.0 });
  s.velocities[3][0] = INFINITY;
  expectReject(s, { "velocities[3][0]" });
  s = good();
  s.positions.pop_back();
  expectReject(s, { "positions has 20 rows" });
  s = good();
  s.times[4] = std::nan("");
  expectReject(s, { "times[4]" });
}

TEST(ScriptValidator, StrictlyIncreasingTimes)
{
  Script s = good();
  s.times[6] = s.times[5];
  expectReject(s, { "times[6]", "times[5]", "strictly increase" });
}

TEST(ScriptValidator, KnotOutsideLimits)
{
  Script s = good();
  s.positions[10][0] = 0.87;  // inside the URDF limit, outside limit + margin
  expectReject(s, { "knot 10", "arm1_joint", "0.870000", "0.898000" });
}

TEST(ScriptValidator, InterpolatedSampleOutsideLimits)
{
  // knots all inside, but the spline overshoots between them
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  s.times = { 0.0, 1.0, 1.05, 2.0 };
  s.positions = { { 2.0, 3.0 }, { 5.30, 3.0 }, { 5.30, 3.0 }, { 2.0, 3.0 } };
  s.velocities = { { 0, 0 }, { 4.0, 0 }, { -4.0, 0 }, { 0, 0 } };
  s.accelerations = { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } };
  expectReject(s, { "sample", "between knots 1 and 2", "arm1_joint position", "5.320000" }, kAt, 1e6);
}

TEST(ScriptValidator, VelocityAndAccelerationLimits)
{
  Script s = good();
  for (std::size_t i = 0; i < s.times.size(); ++i)
    s.times[i] *= 0.2;  // 5x faster: v = 7.85 rad/s
  expectReject(s, { "velocity", "exceeds the limit 6.000000 rad/s" }, kAt, 1e6);
  s = good();
  for (std::size_t i = 0; i < s.times.size(); ++i)
    s.times[i] *= 0.35;  // v ~ 4.5, a ~ 40 -> ok on v
  for (auto& p : s.positions)
    p[1] = 3.0;
  ScriptLimits l = limits();
  l.max_acceleration = 20.0;
  const ValidationResult r = validateScript(s, l, kAt);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("acceleration"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("20.000000 rad/s^2"), std::string::npos) << r.error;
}

TEST(ScriptValidator, StartMustMatchCurrentPosition)
{
  expectReject(good(), { "start", "arm2_joint", "3.000000", "3.200000", "start_tolerance" }, { { 2.0, 3.2 } });
}

TEST(ScriptValidator, TooFewKnotsAndNegativeStart)
{
  Script s = good();
  s.times.resize(1);
  s.positions.resize(1);
  expectReject(s, { "at least 2" });
  s = good();
  for (auto& t : s.times)
    t -= 0.5;
  expectReject(s, { "times[0]", "negative" });
}
