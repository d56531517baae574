#!/usr/bin/python3
"""pioneer_sim_node's firmware limits through its dynamic_reconfigure server
(sim_firmware_limits.test): the same interface as RosAria's."""
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from dynamic_reconfigure.msg import Config, ConfigDescription
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

PKG = 'nasmc'


def wait_for(condition, wall_seconds, step=0.01):
    deadline = time.time() + wall_seconds
    while time.time() < deadline and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(step)
    return condition()


def doubles(config):
    return {p.name: p.value for p in config.doubles}


class SimFirmwareLimits(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.description = None
        cls.update = None
        cls.speeds = []  # (wall time, linear speed)
        rospy.Subscriber('/RosAria/parameter_descriptions', ConfigDescription,
                         cls.on_description)
        rospy.Subscriber('/RosAria/parameter_updates', Config, cls.on_update)
        rospy.Subscriber('/RosAria/pose', Odometry, cls.on_pose)
        cls.cmd = rospy.Publisher('/RosAria/cmd_vel', Twist, queue_size=10)

    @classmethod
    def on_description(cls, msg):
        with cls.lock:
            cls.description = msg

    @classmethod
    def on_update(cls, msg):
        with cls.lock:
            cls.update = msg

    @classmethod
    def on_pose(cls, msg):
        with cls.lock:
            cls.speeds.append((time.time(), msg.twist.twist.linear.x))

    def drive(self, speed, seconds):
        """Sends speed for seconds (wall) at 20 Hz; the speed at the end."""
        end = time.time() + seconds
        while time.time() < end and not rospy.is_shutdown():
            twist = Twist()
            twist.linear.x = speed
            self.cmd.publish(twist)
            time.sleep(0.05)
        with self.lock:
            return self.speeds[-1][1]

    def test_firmware_limits_as_rosaria_offers_them(self):
        self.assertTrue(wait_for(lambda: self.description is not None and
                                 doubles(self.description.dflt).get('trans_accel'), 30))
        dflt = doubles(self.description.dflt)
        self.assertAlmostEqual(0.3, dflt['trans_accel'])
        self.assertAlmostEqual(0.4, dflt['trans_decel'])
        self.assertAlmostEqual(1.745, dflt['rot_accel'])
        self.assertAlmostEqual(2.0, dflt['rot_decel'])
        self.assertTrue(wait_for(lambda: self.update is not None, 10))
        # As RosAria: the values themselves start at 0, "the robot's own".
        self.assertEqual(0.0, doubles(self.update)['trans_accel'])
        self.assertEqual(0.0, rospy.get_param('/RosAria/trans_accel'))
        self.assertTrue(wait_for(lambda: len(self.speeds) > 5, 10))

        # Speed after 1 s of a 0.6 m/s command, from rest: the firmware's
        # ramp (0.3 m/s^2, then 0.5 m/s^2) through the robot's lag.
        self.drive(0.0, 1.0)
        slow = self.drive(0.6, 1.0)
        self.drive(0.0, 4.0)
        client = dynamic_reconfigure.client.Client('/RosAria', timeout=15)
        client.update_configuration({'trans_accel': 0.5})
        self.assertTrue(wait_for(
            lambda: doubles(self.update)['trans_accel'] == 0.5, 10))
        # 0 or less leaves the firmware as it is.
        client.update_configuration({'trans_accel': 0.0})
        self.assertTrue(wait_for(
            lambda: doubles(self.update)['trans_accel'] == 0.0, 10))
        self.assertLess(abs(self.drive(0.0, 1.0)), 0.01)
        fast = self.drive(0.6, 1.0)
        print('speed 1 s into a 0.6 m/s command: %.3f m/s at 0.3 m/s^2, '
              '%.3f m/s at 0.5 m/s^2' % (slow, fast))
        sys.stdout.flush()
        self.assertLess(slow, 0.3 + 1e-6)  # never beyond the ramp itself
        self.assertGreater(slow, 0.1)
        self.assertGreater(fast, 1.3 * slow)
        self.assertLess(fast, 0.5 + 1e-6)
        self.drive(0.0, 0.5)


if __name__ == '__main__':
    rospy.init_node('sim_firmware_limits_test')
    rostest.rosrun(PKG, 'sim_firmware_limits', SimFirmwareLimits, sys.argv)
