#!/usr/bin/python3
"""nasmc_node's /diagnostics with the simulated robot (pioneer_sim_node as
RosAria, owning /clock at 5x).

Normal tracking of the disturbed pentagon: every nasmc_node status OK, the
hardware_id the driver's namespace, each expected status present. Odometry
at half rate (~fault/odometry_every 2): "odometry rate" WARN. Odometry
stopped (~fault/odometry_every 0): "odometry rate" ERROR, "odometry age"
no longer OK, and the node's summary level ERROR."""
import os
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import UInt32

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'
PREFIX = 'nasmc_node: '
EXPECTED = ['odometry rate', 'odometry age', 'tracking', 'command saturation',
            'limits', 'command delay', 'adaptation', 'telemetry']


class Diagnostics(unittest.TestCase):
    def setUp(self):
        rospy.init_node('diagnostics_test')
        self.lock = threading.Lock()
        self.reports = []  # (ros time, {name: status})
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics,
                         queue_size=100)
        self.every = rospy.Publisher('/RosAria/fault/odometry_every', UInt32,
                                     queue_size=5, latch=True)

    def on_diagnostics(self, msg):
        statuses = {s.name[len(PREFIX):]: s for s in msg.status
                    if s.name.startswith(PREFIX)}
        if statuses:
            with self.lock:
                self.reports.append((msg.header.stamp.to_sec(), statuses))

    def since(self, t):
        with self.lock:
            return [r for r in self.reports if r[0] > t]

    def wait_level(self, name, level, since, wall=30):
        found = faultlib.wait_for(
            lambda: any(r[1].get(name) is not None and r[1][name].level == level
                        for r in self.since(since)), wall)
        levels = [(round(t, 1), r[name].level) for t, r in self.since(since) if name in r]
        self.assertTrue(found, '%s never reached level %d: %s' % (name, level, levels))
        return [r for t, r in self.since(since) if name in r and r[name].level == level][0]

    def test_levels(self):
        # 5x, not 10x: "all OK" includes the adaptation status, and on a
        # busy machine a 10x robot gets its commands a packet late often
        # enough that the first corner teaches g_hat_angular down to g_min
        # (the warning is right then; the robot of this test is not slow).
        sim = faultlib.start_simulator('RosAria', {
            'scenario_file': SCENARIO, 'publish_clock': True,
            'real_time_factor': 5.0})
        node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'})
        try:
            # Normal tracking: the rate window (5 reports) filled, all OK.
            self.assertTrue(faultlib.wait_for(
                lambda: rospy.Time.now().to_sec() > 15.0, 60), node.text()[-3000:])
            normal = self.since(8.0)
            self.assertGreaterEqual(len(normal), 5, node.text()[-3000:])
            for t, statuses in normal:
                self.assertEqual(sorted(EXPECTED), sorted(statuses))
                bad = [(n, s.level, s.message) for n, s in statuses.items()
                       if s.level != DiagnosticStatus.OK]
                self.assertEqual([], bad, 'at %.1f s' % t)
                self.assertTrue(all(s.hardware_id.endswith('RosAria')
                                    for s in statuses.values()),
                                [s.hardware_id for s in statuses.values()])

            # Half rate.
            t_half = rospy.Time.now().to_sec()
            self.every.publish(UInt32(data=2))
            warn = self.wait_level('odometry rate', DiagnosticStatus.WARN, t_half)
            self.assertIn('too low', warn['odometry rate'].message)

            # Stopped.
            t_stop = rospy.Time.now().to_sec()
            self.every.publish(UInt32(data=0))
            error = self.wait_level('odometry rate', DiagnosticStatus.ERROR, t_stop)
            self.assertNotEqual(DiagnosticStatus.OK, error['odometry age'].level)
        finally:
            node.stop()
            sim.stop()


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'diagnostics', Diagnostics)
