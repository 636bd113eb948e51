// Loads the rig's URDF with urdfdom (the C++ parser every ROS node uses) and checks the memo's
// masses, the joint limits and the joint axes (UCB/ERL M91/35, section 4.1).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>

namespace
{

urdf::ModelInterfaceSharedPtr load()
{
  urdf::ModelInterfaceSharedPtr m = urdf::parseURDFFile(SKATER_URDF);
  if (!m)
    throw std::runtime_error("urdfdom failed to parse " SKATER_URDF);
  return m;
}

double mass(const urdf::ModelInterfaceSharedPtr& m, const std::string& link)
{
  auto l = m->getLink(link);
  if (!l || !l->inertial)
    throw std::runtime_error("no inertial on " + link);
  return l->inertial->mass;
}

}  // namespace

TEST(Urdfdom, MassesAreTheMemos)
{
  auto m = load();
  EXPECT_DOUBLE_EQ(mass(m, "middle_body"), 0.115);
  EXPECT_DOUBLE_EQ(mass(m, "motor1"), 0.203);
  EXPECT_DOUBLE_EQ(mass(m, "motor2"), 0.203);
  EXPECT_DOUBLE_EQ(mass(m, "arm1"), 0.060);
  EXPECT_DOUBLE_EQ(mass(m, "arm2"), 0.060);
  EXPECT_DOUBLE_EQ(mass(m, "arm1_weight"), 0.253);
  EXPECT_DOUBLE_EQ(mass(m, "arm2_weight"), 0.253);
  double total = 0;
  for (const auto& kv : m->links_)
    if (kv.second->inertial)
      total += kv.second->inertial->mass;
  EXPECT_NEAR(total, 1.147, 1e-12);
}

TEST(Urdfdom, JointsLimitsAxesAndGeometry)
{
  auto m = load();
  auto free = m->getJoint("free_joint");
  ASSERT_TRUE(free);
  EXPECT_EQ(free->type, urdf::Joint::CONTINUOUS);
  EXPECT_EQ(free->parent_link_name, "world");
  EXPECT_EQ(free->child_link_name, "middle_body");
  EXPECT_DOUBLE_EQ(free->axis.z, 1.0);
  ASSERT_TRUE(free->dynamics);
  EXPECT_GT(free->dynamics->friction, 0.0);
  EXPECT_GT(free->dynamics->damping, 0.0);
  const double sx[2] = { -0.125, 0.125 };
  for (int i = 0; i < 2; ++i)
  {
    auto j = m->getJoint("arm" + std::to_string(i + 1) + "_joint");
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, urdf::Joint::REVOLUTE);
    EXPECT_EQ(j->parent_link_name, "middle_body");
    EXPECT_DOUBLE_EQ(j->axis.x, 0.0);
    EXPECT_DOUBLE_EQ(j->axis.y, 0.0);
    EXPECT_DOUBLE_EQ(j->axis.z, 1.0);
    ASSERT_TRUE(j->limits);
    EXPECT_DOUBLE_EQ(j->limits->lower, 0.848);
    EXPECT_DOUBLE_EQ(j->limits->upper, 5.370);
    EXPECT_DOUBLE_EQ(j->parent_to_joint_origin_transform.position.x, sx[i]);
    EXPECT_DOUBLE_EQ(j->parent_to_joint_origin_transform.position.y, 0.0);
    // the weight's centre of mass is 16.2 cm from the arm pivot
    auto w = m->getJoint("arm" + std::to_string(i + 1) + "_weight_mount");
    ASSERT_TRUE(w);
    EXPECT_EQ(w->type, urdf::Joint::FIXED);
    const auto& p = w->parent_to_joint_origin_transform.position;
    EXPECT_DOUBLE_EQ(std::hypot(p.x, p.y), 0.162);
    // home = fully folded: at psi = 0 the arm points inward (towards the free joint)
    double r, pp, yaw;
    j->parent_to_joint_origin_transform.rotation.getRPY(r, pp, yaw);
    EXPECT_NEAR(std::cos(yaw) * p.x * -sx[i] / std::abs(sx[i]), 0.162, 1e-12);
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
