#!/usr/bin/python3
"""Two simulated hours of the disturbed pentagon with nasmc_node and the
simulated robot (pioneer_sim_node as RosAria, owning /clock), telemetry on.

Asserts: the node's resident memory (VmRSS) after the first 5 simulated
minutes grows by less than 1 MiB to the end; tracking holds to the end (RMS
position error of each complete 10-minute window after the first under
~rms_bound, no supervisor stop, the node running at the end); the travelled
path stays within ~travelled_path_max poses. The simulator waits for each
command, so a slow machine slows the run without changing it: the real-time
factor reached is logged, not asserted (a shared machine's speed is no
verdict); the run must end within ~max_wall seconds."""
import math
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'faults'))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'
WINDOW = 600.0  # [s] of simulated time per tracking window


def rss_kib(pid):
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError('no VmRSS for pid %d' % pid)


class LongRun(unittest.TestCase):
    def setUp(self):
        rospy.init_node('long_run_test')
        self.lock = threading.Lock()
        self.windows = {}   # window index -> [sum of e^2, count]
        self.stops = 0
        self.last = None
        self.path_poses = 0
        from nasmc.msg import ControllerState
        rospy.Subscriber('/nasmc_node/state', ControllerState, self.on_state,
                         queue_size=2000)
        if rospy.get_param('~watch_path', True):
            rospy.Subscriber('/nasmc_node/travelled_path', Path, self.on_path,
                             queue_size=2)

    def on_state(self, msg):
        with self.lock:
            self.last = msg
            if msg.mode == msg.MODE_SUPERVISOR_STOP:
                self.stops += 1
            if msg.mode == msg.MODE_RUNNING:
                w = self.windows.setdefault(int(msg.trajectory_time // WINDOW), [0.0, 0])
                w[0] += msg.position_error ** 2
                w[1] += 1

    def on_path(self, msg):
        with self.lock:
            self.path_poses = max(self.path_poses, len(msg.poses))

    def sim_time(self):
        with self.lock:
            return self.last.trajectory_time if self.last else 0.0

    def test_two_hours(self):
        duration = float(rospy.get_param('~duration', 7200.0))
        warmup = float(rospy.get_param('~warmup', 300.0))
        factor = float(rospy.get_param('~real_time_factor', 60.0))
        max_wall = float(rospy.get_param('~max_wall', 600.0))
        bound = float(rospy.get_param('~rms_bound', 0.03))
        path_max = int(rospy.get_param('/nasmc_node/travelled_path_max', 4000))
        sim = faultlib.start_simulator('RosAria', {
            'scenario_file': SCENARIO, 'publish_clock': True,
            'real_time_factor': factor, 'wait_for_command': 1.0})
        node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'},
            params={'trigger': 'odometry', 'telemetry': True,
                    'lcm_url': 'udpm://239.255.76.67:7751?ttl=0'})
        try:
            self.assertTrue(faultlib.wait_for(lambda: self.sim_time() >= warmup, 120),
                            node.text()[-3000:])
            rss_start = rss_kib(node.proc.pid)
            wall_start, sim_start = time.time(), self.sim_time()
            rss_max = rss_start
            samples = []
            deadline = time.time() + max_wall
            while self.sim_time() < duration and time.time() < deadline and node.alive():
                time.sleep(1.0)
                rss = rss_kib(node.proc.pid)
                rss_max = max(rss_max, rss)
                samples.append((round(self.sim_time()), rss))
            wall = time.time() - wall_start
            reached = self.sim_time()
            rss_end = rss_kib(node.proc.pid) if node.alive() else -1
        finally:
            node.stop()
            sim.stop()
        achieved = (reached - sim_start) / wall
        rospy.loginfo('long run: %.0f s simulated in %.0f s wall (%.1fx); VmRSS %d KiB at '
                      '%.0f s, %d at the end, at most %d', reached - sim_start, wall,
                      achieved, rss_start, warmup, rss_end, rss_max)
        self.assertGreaterEqual(reached, duration, 'stopped at %.0f s:\n%s'
                                % (reached, node.text()[-3000:]))
        rospy.loginfo('long run: VmRSS [KiB] by simulated time: %s', samples[::20])
        self.assertLess(rss_max - rss_start, 1024,
                        'VmRSS grew from %d KiB: %s' % (rss_start, samples[::60]))
        with self.lock:
            windows = sorted(self.windows.items())
            last, stops, poses = self.last, self.stops, self.path_poses
        self.assertEqual(0, stops)
        self.assertEqual(last.MODE_RUNNING, last.mode)
        self.assertLessEqual(poses, path_max)
        # the first window holds the start; the last one open when the run
        # stopped may hold a few samples only (one corner's worth)
        last_window = windows[-1][0] if windows else 0
        rms = [(i, math.sqrt(s / n)) for i, (s, n) in windows
               if 1 <= i < last_window and n > 0]
        rospy.loginfo('long run: RMS error per %.0f s window: %s', WINDOW,
                      ', '.join('%.4f' % r for _, r in rms))
        self.assertGreaterEqual(len(rms), int(duration / WINDOW) - 1)
        self.assertEqual([], [(i, r) for i, r in rms if not r < bound])


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'long_run', LongRun)
