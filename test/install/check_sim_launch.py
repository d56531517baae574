#!/usr/bin/python3
"""Checks a running `roslaunch nasmc sim.launch` from an install space.

Waits for nasmc_node's ~state until the reference clock reaches --until,
then prints one line per check, "ok ..." or "FAIL ...":

  executables  nasmc_node and the simulated robot run from PREFIX
  tracking     the controller ran (MODE_RUNNING, steps taken) and its
               position error stayed below --bound between --from and --until

Exits 0 when every check passed, 1 otherwise.
"""

import argparse
import os
import sys
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from nasmc.msg import ControllerState


def node_executable(name):
    """Path of the executable behind a ROS node, through its pid."""
    proxy = xmlrpc.client.ServerProxy(rosnode.get_api_uri(rosgraph.Master("/check"), name))
    _, _, pid = proxy.getPid("/check")
    return os.path.realpath(f"/proc/{pid}/exe")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prefix", required=True, help="the install space")
    parser.add_argument("--state", default="/nasmc_node/state")
    parser.add_argument("--from", dest="start", type=float, default=10.0,
                        help="[s] reference clock where the error is first checked")
    parser.add_argument("--until", type=float, default=25.0,
                        help="[s] reference clock where the check ends")
    parser.add_argument("--bound", type=float, default=0.05, help="[m]")
    parser.add_argument("--wall-timeout", type=float, default=60.0, help="[s]")
    args = parser.parse_args()

    rospy.init_node("install_space_check", anonymous=True, disable_signals=True)
    seen = {"count": 0, "running": 0, "max_error": 0.0, "last": None}

    def on_state(msg):
        seen["count"] += 1
        seen["last"] = msg
        if msg.mode == ControllerState.MODE_RUNNING:
            seen["running"] += 1
        if args.start <= msg.trajectory_time <= args.until:
            seen["max_error"] = max(seen["max_error"], msg.position_error)

    rospy.Subscriber(args.state, ControllerState, on_state, queue_size=100)
    failed = 0
    prefix = os.path.realpath(args.prefix) + os.sep
    try:
        rospy.wait_for_message(args.state, ControllerState, timeout=args.wall_timeout)
        for name in ("/nasmc_node", "/RosAria"):
            exe = node_executable(name)
            if exe.startswith(prefix):
                print(f"ok executables: {name} runs {exe}")
            else:
                print(f"FAIL executables: {name} runs {exe}, not from {prefix}")
                failed += 1
    except (rospy.ROSException, rosnode.ROSNodeIOException, OSError) as err:
        print(f"FAIL executables: {err}")
        failed += 1

    # Wall time: the launch owns a /clock that runs faster.
    wall_end = time.monotonic() + args.wall_timeout
    while time.monotonic() < wall_end:
        last = seen["last"]
        if last is not None and last.trajectory_time >= args.until:
            break
        time.sleep(0.1)
    last = seen["last"]
    if last is None or last.trajectory_time < args.until:
        reached = "none" if last is None else f"{last.trajectory_time:.1f} s"
        print(f"FAIL tracking: the reference clock did not reach {args.until} s "
              f"within {args.wall_timeout} s of wall time (last: {reached})")
        failed += 1
    elif seen["running"] == 0 or last.step == 0:
        print(f"FAIL tracking: the node never stepped (mode {last.mode})")
        failed += 1
    elif seen["max_error"] > args.bound:
        print(f"FAIL tracking: position error up to {seen['max_error']:.4f} m between "
              f"{args.start} and {args.until} s (bound {args.bound} m)")
        failed += 1
    else:
        print(f"ok tracking: {last.controller}, {last.step} steps, position error at most "
              f"{seen['max_error']:.4f} m between {args.start} and {args.until} s "
              f"({seen['count']} states)")
    rospy.signal_shutdown("done")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
