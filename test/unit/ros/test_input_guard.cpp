// The checked cloud subscription's deserializer (input_guard.h): what it delivers and refuses, and
// that it does not own its stage's InputGuard. roscpp keeps a subscription's helper until
// ros::shutdown() clears the subscriptions, which can be after the nodelet was unloaded; a guard
// owned by the helper then died last, and its diagnostics timer with it, on the unloaded nodelet's
// deleted callback queue (the manager's SIGSEGV at shutdown). No master needed.
#include <gtest/gtest.h>

#include <pcl_conversions/pcl_conversions.h>
#include <ros/serialization.h>

#include "rgbd_people_tracking/ros/input_guard.h"

using namespace rgbd_people_tracking;

namespace
{
std::vector<uint8_t> serialized(const sensor_msgs::PointCloud2& message)
{
  std::vector<uint8_t> buffer(ros::serialization::serializationLength(message));
  ros::serialization::OStream stream(buffer.data(), static_cast<uint32_t>(buffer.size()));
  ros::serialization::serialize(stream, message);
  return buffer;
}

sensor_msgs::PointCloud2 twoPointCloud()
{
  Cloud cloud;
  PointT p;
  p.x = 1.0f;
  p.y = 0.5f;
  p.z = 3.0f;
  cloud.push_back(p);
  p.x = -1.0f;
  cloud.push_back(p);
  sensor_msgs::PointCloud2 message;
  pcl::toROSMsg(cloud, message);
  return message;
}

boost::shared_ptr<const Cloud> deserialize(const ros::SubscriptionCallbackHelperPtr& helper,
                                           std::vector<uint8_t> buffer, uint32_t length)
{
  ros::SubscriptionCallbackHelperDeserializeParams params;
  params.buffer = buffer.data();
  params.length = length;
  auto header = boost::make_shared<ros::M_string>();
  (*header)["callerid"] = "/sender";
  params.connection_header = header;
  return boost::static_pointer_cast<const Cloud>(helper->deserialize(params));
}

long refusalsOn(InputGuard& guard, const std::string& topic)
{
  for (const diagnostic_msgs::KeyValue& value : guard.diagnostics().values)
    if (value.key == "refused on " + topic)
      return std::stol(value.value);
  return 0;
}
}  // namespace

TEST(CheckedCloudHelper, DeliversGoodCloudsRefusesMalformedOnesAndDoesNotOwnTheGuard)
{
  auto guard = std::make_shared<InputGuard>("/test_stage");
  const ros::SubscriptionCallbackHelperPtr helper =
      checkedCloudHelper([](const ros::MessageEvent<const Cloud>&) {}, guard, "/cloud");
  EXPECT_EQ(guard.use_count(), 1) << "the subscription must not keep the stage's guard alive";

  const std::vector<uint8_t> good = serialized(twoPointCloud());
  const boost::shared_ptr<const Cloud> cloud = deserialize(helper, good, static_cast<uint32_t>(good.size()));
  ASSERT_TRUE(cloud);
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_FLOAT_EQ(cloud->points[1].x, -1.0f);
  EXPECT_EQ(refusalsOn(*guard, "/cloud"), 0);

  // Cut short in transit, and a layout whose rows need more bytes than it carries: refused, counted.
  EXPECT_FALSE(deserialize(helper, good, static_cast<uint32_t>(good.size() / 2)));
  sensor_msgs::PointCloud2 lying = twoPointCloud();
  lying.width = 1000;
  lying.row_step = lying.width * lying.point_step;
  const std::vector<uint8_t> bad = serialized(lying);
  EXPECT_FALSE(deserialize(helper, bad, static_cast<uint32_t>(bad.size())));
  EXPECT_EQ(refusalsOn(*guard, "/cloud"), 2);

  // The stage is gone (its nodelet unloaded) while the subscription lingers: nothing is delivered.
  guard.reset();
  EXPECT_FALSE(deserialize(helper, good, static_cast<uint32_t>(good.size())));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
