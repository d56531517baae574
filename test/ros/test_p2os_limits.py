#!/usr/bin/python3
"""nasmc_node reads p2os's limit parameters (p2os_limits.test)."""
import os
import sys
import threading
import unittest

import rospy
import rostest
from nasmc.msg import DriveLimits

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'faults'))
from faultlib import wait_for  # noqa: E402

PKG = 'nasmc'
EPS = 1e-9


class P2osLimits(unittest.TestCase):
    def test_p2os_parameters_bound_the_limits(self):
        lock = threading.Lock()
        got = []

        def on_limits(msg):
            with lock:
                got.append(msg)

        rospy.Subscriber('/nasmc_node/limits', DriveLimits, on_limits)
        last = lambda: got[-1] if got else None

        def shows(speed, accel):
            m = last()
            return (m is not None and m.driver_heard and
                    all(abs(m.max_speed[i] - speed[i]) < EPS and
                        abs(m.max_accel[i] - accel[i]) < EPS for i in range(2)))

        # max_xaccel 0 is unknown, max_xdecel -0.25 counts as 0.25,
        # max_yawdecel 3.0 (positive) is not sent by p2os: unknown.
        self.assertTrue(wait_for(lambda: shows((0.5, 1.2), (0.25, 1.745)), 30),
                        repr(last()))
        m = last()
        self.assertEqual('p2os', m.driver)
        self.assertEqual('/p2os', m.driver_namespace)
        self.assertEqual(['/p2os/max_xspeed', '/p2os/max_yawspeed'],
                         list(m.max_speed_source))
        self.assertEqual(['/p2os/max_xdecel', '/p2os/max_yawaccel'],
                         list(m.max_accel_source))
        self.assertEqual((0.0, 1.745), tuple(m.driver_accel))
        self.assertEqual((0.25, 0.0), tuple(m.driver_decel))

        # A restarted p2os with other parameters: followed.
        rospy.set_param('/p2os/max_xaccel', 0.2)
        self.assertTrue(wait_for(lambda: shows((0.5, 1.2), (0.2, 1.745)), 15),
                        repr(last()))
        self.assertEqual('/p2os/max_xaccel', last().max_accel_source[0])
        rospy.delete_param('/p2os/max_xspeed')
        self.assertTrue(wait_for(lambda: shows((0.75, 1.2), (0.2, 1.745)), 15),
                        repr(last()))
        self.assertEqual('own setting', last().max_speed_source[0])


if __name__ == '__main__':
    rospy.init_node('p2os_limits_test')
    rostest.rosrun(PKG, 'p2os_limits', P2osLimits, sys.argv)
