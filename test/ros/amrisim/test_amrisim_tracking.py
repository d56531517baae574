#!/usr/bin/python3
"""Tracking through the real driver: amrisim.launch (AMRISim, RosAria,
nasmc_node with its defaults) runs the trajectory of the .test file in real
time; this test reads ~state and asserts the RMS position error between
~settle_time and ~end_time (trajectory time) and the share of that time
within 20 mm, and that every command was finite and within the limits the
node had in effect. It prints what it measured."""
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import amrisimlib  # noqa: E402
from amrisimlib import faultlib  # noqa: E402


class AmrisimTracking(unittest.TestCase):
    def test_tracking(self):
        rospy.init_node('amrisim_tracking_test')
        settle = rospy.get_param('~settle_time')
        end = rospy.get_param('~end_time')
        rms_bound = rospy.get_param('~rms_bound')
        min_share = rospy.get_param('~min_share_within_20mm')
        rec = faultlib.Recorder('/RosAria/cmd_vel', '/nasmc_node/state')
        self.assertTrue(faultlib.wait_for(
            lambda: rec.snapshot()[1] and rec.snapshot()[1][-1].trajectory_time >= end,
            end + 60), 'trajectory time did not reach %.0f s' % end)
        commands, states, _ = rec.snapshot()
        rms, worst, n = faultlib.rms_error(states, settle, end)
        share = amrisimlib.share_within(states, settle, end)
        last = states[-1]
        self.assertGreater(n, 9 * (end - settle), 'steps missing')
        problems = faultlib.command_violations(
            [c for c in commands if c[0] >= states[0].header.stamp.to_sec()],
            list(last.max_speed), [1e9, 1e9], 0.1)
        self.assertEqual([], problems[:5])
        print('%s: RMS %.4f m (max %.4f m) over %d steps in [%.0f, %.0f] s, %.0f %% '
              'within 20 mm; limits in effect %.3f m/s^2, %.3f rad/s^2; delay %d samples'
              % (rospy.get_param('/nasmc_node/trajectory/type'), rms, worst, n, settle, end,
                 100 * share, last.max_accel[0], last.max_accel[1], last.delay_steps))
        self.assertLess(rms, rms_bound)
        self.assertGreaterEqual(share, min_share)


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'amrisim_tracking', AmrisimTracking)
