// The generated C++ message serialises and deserialises to the same values.
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <skater_msgs/InertiaCoefficients.h>

TEST(SkaterMsgs, InertiaCoefficientsRoundTrip) {
  skater_msgs::InertiaCoefficients k;
  k.mode = skater_msgs::InertiaCoefficients::MODE_FREE;
  k.k11 = 0.0055;
  k.k12 = -0.0058;
  k.k13 = 0.0019;
  k.k22 = 0.0171;
  k.k23 = -0.0058;
  k.k33 = 0.0055;
  uint32_t n = ros::serialization::serializationLength(k);
  EXPECT_EQ(n, 4u + 4u + 6u * 8u);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, k);
  skater_msgs::InertiaCoefficients r;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, r);
  EXPECT_EQ(r.mode, "free");
  EXPECT_DOUBLE_EQ(r.k13, 0.0019);
  EXPECT_DOUBLE_EQ(r.k33, 0.0055);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
