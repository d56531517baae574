// nasmc_node: NA-SMC trajectory tracking for a Pioneer through RosAria or
// p2os. See controller_node.hpp and config/node.yaml.
#include <malloc.h>

#include <csignal>
#include <exception>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "controller_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop_requested = 0;
void request_stop(int) { g_stop_requested = 1; }
}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT/SIGTERM handling: the last command must be zero, so the
  // node publishes it before roscpp shuts the connections down.
  ros::init(argc, argv, "nasmc_node", ros::init_options::NoSigintHandler);
  // Large short-lived blocks (the travelled path serialized, ~400 kB a
  // second) go to mmap and back: glibc's rising threshold would take them
  // from the heap instead, which then grows by fragments over hours.
  mallopt(M_MMAP_THRESHOLD, 64 * 1024);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  nasmc_node::ControllerNode node(nh, pnh);
  try {
    node.init();
  } catch (const std::exception& e) {
    ROS_FATAL("nasmc_node cannot start: %s", e.what());
    ros::shutdown();
    return 1;
  }

  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok() && !g_stop_requested) queue->callAvailable(ros::WallDuration(0.01));

  if (ros::ok()) {
    node.publish_zero();
    // Give the zero a moment to leave before the sockets close.
    ros::WallDuration(0.1).sleep();
  }
  node.log_timing_summary();
  ros::shutdown();
  return 0;
}
