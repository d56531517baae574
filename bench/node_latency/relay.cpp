// Relay for bench/node_latency: copies each odometry into a Twist and
// publishes it, with no control in between. Same roscpp, same message types,
// same transport hints and the same single-threaded callback loop as
// nasmc_node, so the difference of the two latencies is the controller's.
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

namespace {
ros::Publisher cmd_pub;

void on_odometry(const nav_msgs::Odometry::ConstPtr& msg) {
  geometry_msgs::Twist twist;
  twist.linear.x = msg->twist.twist.linear.x;
  twist.angular.z = msg->twist.twist.angular.z;
  // The stamp goes back to the probe so that it can match replies exactly.
  twist.angular.x = msg->header.stamp.sec;
  twist.angular.y = msg->header.stamp.nsec;
  cmd_pub.publish(twist);
}
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "latency_relay");
  ros::NodeHandle nh;
  cmd_pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  ros::Subscriber sub = nh.subscribe("odom", 20, on_odometry, ros::TransportHints().tcpNoDelay());
  // nasmc_node's loop: the global queue, woken by each message.
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok()) queue->callAvailable(ros::WallDuration(0.01));
  return 0;
}
