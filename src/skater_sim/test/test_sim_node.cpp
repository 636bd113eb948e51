// rostest client of the sim node on the UDP transport: command frames get sensor frames back
// (lockstep advances one cycle each), ground truth is published, services change faults, state
// and physics, and refuse bad requests naming the bad value.
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <skater_can/bus.h>
#include <skater_can/codec.h>
#include <skater_msgs/SimGroundTruth.h>
#include <skater_msgs/SimInjectFault.h>
#include <skater_msgs/SimReset.h>
#include <skater_msgs/SimSetPhysics.h>

#include <memory>

namespace sc = skater_can;

namespace
{
std::unique_ptr<sc::Bus> g_bus;
uint8_t g_seq = 0;

/// Sends one command; returns true and the sensor frame if one came back within timeout.
bool exchange(sc::SensorFrame& s, bool enable = false, int16_t sp = 0, double timeout_s = 0.5)
{
  sc::CommandFrame c;
  c.seq = g_seq++;
  c.enable = enable;
  c.clear_fault = !enable;  // acknowledges the box's power-up (protocol 2), as a driver does
  c.setpoint = { { sp, sp } };
  if (!g_bus->send(sc::encode(c)))
    return false;
  const auto until = ros::WallTime::now() + ros::WallDuration(timeout_s);
  sc::Frame f;
  while (ros::WallTime::now() < until)
  {
    if (!g_bus->receive(f, std::chrono::milliseconds(20)).ok())
      continue;
    if (sc::kindOf(f) == sc::MessageKind::kSensor && sc::decode(f, s).ok() && s.seq_echo == c.seq)
      return true;
  }
  return false;
}

void drain()
{
  sc::Frame f;
  while (g_bus->receive(f, std::chrono::milliseconds(50)).ok())
  {
  }
}
}  // namespace

TEST(SimNode, AnswersCommandsAndPublishesGroundTruth)
{
  ros::NodeHandle nh;
  skater_msgs::SimGroundTruth last;
  int n = 0;
  auto sub = nh.subscribe<skater_msgs::SimGroundTruth>("/sim/ground_truth", 100,
                                                       [&](const skater_msgs::SimGroundTruthConstPtr& m) {
                                                         last = *m;
                                                         ++n;
                                                       });
  // the node may still be starting: wait for its publisher, then retry the first exchange
  for (int i = 0; i < 200 && ros::ok() && sub.getNumPublishers() == 0; ++i)
    ros::WallDuration(0.05).sleep();
  ASSERT_GT(sub.getNumPublishers(), 0u) << "sim node not up";
  sc::SensorFrame s;
  bool first = false;
  for (int i = 0; i < 100 && !first && ros::ok(); ++i)
    first = exchange(s, false, 0, 0.2);
  ASSERT_TRUE(first) << "no sensor frame from the sim node";
  drain();
  int answered = 0;
  for (int k = 0; k < 2500; ++k)
    answered += exchange(s, true, 300) ? 1 : 0;
  EXPECT_EQ(answered, 2500);
  EXPECT_TRUE(s.motors_enabled);
  const auto until = ros::WallTime::now() + ros::WallDuration(5.0);
  while (ros::ok() && ros::WallTime::now() < until && (n == 0 || last.cycle < 2500))
  {
    ros::spinOnce();
    exchange(s, true, 300, 0.05);  // lockstep: time (and ground truth) advances only with commands
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(n, 0) << "no ground truth published";
  EXPECT_GE(last.cycle, 2500u);
  EXPECT_TRUE(last.motors_enabled);
  EXPECT_GT(std::abs(last.psi1_dot) + std::abs(last.psi1 - 3.109), 1e-3) << "arm did not move";
}

TEST(SimNode, ServicesInjectFaultsResetAndRefuseBadInput)
{
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/sim/inject_fault", 10000));
  skater_msgs::SimInjectFault f;
  f.request.drop_tx = 1.0;
  ASSERT_TRUE(ros::service::call("/sim/inject_fault", f));
  EXPECT_TRUE(f.response.success) << f.response.message;
  sc::SensorFrame s;
  ros::WallDuration(0.1).sleep();  // applied by the box loop between frames
  exchange(s, false, 0, 0.1);
  int answered = 0;
  for (int k = 0; k < 20; ++k)
    answered += exchange(s, false, 0, 0.05) ? 1 : 0;
  EXPECT_EQ(answered, 0) << "drop_tx = 1 should silence the box";
  f.request.drop_tx = 0.0;
  ASSERT_TRUE(ros::service::call("/sim/inject_fault", f));
  ros::WallDuration(0.1).sleep();
  exchange(s, false, 0, 0.1);
  EXPECT_TRUE(exchange(s, false, 0, 1.0));
  f.request.drop_rx = 2.0;
  ASSERT_TRUE(ros::service::call("/sim/inject_fault", f));
  EXPECT_FALSE(f.response.success);
  EXPECT_NE(f.response.message.find("drop_rx"), std::string::npos) << f.response.message;

  skater_msgs::SimReset r;
  r.request.psi1 = 0.1;  // below the stop
  r.request.psi2 = 3.0;
  ASSERT_TRUE(ros::service::call("/sim/reset", r));
  EXPECT_FALSE(r.response.success);
  EXPECT_NE(r.response.message.find("psi1"), std::string::npos) << r.response.message;
  r.request.psi1 = 2.0;
  ASSERT_TRUE(ros::service::call("/sim/reset", r));
  EXPECT_TRUE(r.response.success) << r.response.message;

  skater_msgs::SimSetPhysics p;
  p.request.keys = { "free_joint/coulomb_torque" };
  p.request.values = { -1.0 };
  ASSERT_TRUE(ros::service::call("/sim/set_physics", p));
  EXPECT_FALSE(p.response.success);
  EXPECT_NE(p.response.message.find("free_joint/coulomb_torque"), std::string::npos) << p.response.message;
  p.request.mode = "memo-ideal";
  p.request.keys = { "free_joint/tether_stiffness" };
  p.request.values = { 1e-5 };
  ASSERT_TRUE(ros::service::call("/sim/set_physics", p));
  EXPECT_TRUE(p.response.success) << p.response.message;
  EXPECT_TRUE(exchange(s, false, 0, 1.0));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node");
  ros::NodeHandle pnh("~");
  std::string spec;
  pnh.param<std::string>("transport", spec, "udp://127.0.0.1:20110?local=20111");
  sc::BusOptions o;
  o.rx_ids = sc::driverRxIds();
  g_bus = sc::openBus(spec, o);
  const int rc = RUN_ALL_TESTS();
  g_bus.reset();
  return rc;
}
