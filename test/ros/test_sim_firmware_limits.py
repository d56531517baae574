#!/usr/bin/python3
"""pioneer_sim_node's firmware limits through its dynamic_reconfigure server
(sim_firmware_limits.test): the same interface as RosAria's."""
import os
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

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'faults'))
from faultlib import wait_for  # noqa: E402

PKG = 'nasmc'


def doubles(config):
    return {p.name: p.value for p in config.doubles}


class SimFirmwareLimits(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.description = None
        cls.update = None
        cls.speeds = []  # (stamp [s], linear speed)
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
            cls.speeds.append((msg.header.stamp.to_sec(), msg.twist.twist.linear.x))

    def drive(self, speed, seconds):
        """Sends speed for seconds (wall) at 20 Hz; the (stamp, speed) of the
        odometry received meanwhile."""
        with self.lock:
            first = len(self.speeds)
        end = time.time() + seconds
        while time.time() < end and not rospy.is_shutdown():
            twist = Twist()
            twist.linear.x = speed
            self.cmd.publish(twist)
            time.sleep(0.05)
        with self.lock:
            return self.speeds[first:]

    @staticmethod
    def ramp_speed(samples, count, t0=0.1):
        """The speed `count` samples into the ramp from rest, counted from
        the first sample that moves, by the samples' stamps: a late timer
        makes the simulator step the samples it missed and publish only the
        last. None when that sample, or one before it, was not published."""
        # at rest the speed decays below 1e-6 (asserted); the ramp's first
        # sample is above 5e-3
        moving = [k for k, (_, v) in enumerate(samples) if v > 1e-3]
        if not moving or moving[0] == 0:
            return None
        start = moving[0]
        # from the last sample at rest, so that the first one that moves
        # is the ramp's first
        index = [int(round((stamp - samples[start][0]) / t0))
                 for stamp, _ in samples[start - 1:]]
        if index[:count + 1] != list(range(-1, count)):
            return None
        return samples[start + count - 1][1]

    def measure_ramp(self):
        """Speed 10 samples (1 s) into a 0.6 m/s command from rest; a ramp
        that lost a sample to a late timer is driven again."""
        for _ in range(4):
            self.drive(0.0, 4.0)
            rest = self.drive(0.0, 1.0)
            self.assertLess(abs(rest[-1][1]), 1e-6)
            speed = self.ramp_speed(rest + self.drive(0.6, 1.5), 10)
            if speed is not None:
                return speed
            print('a ramp lost a sample to a late timer; driving it again')
        self.fail('four ramps from rest, each with a sample not published')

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

        # The firmware's ramp (0.3 m/s^2, then 0.5 m/s^2) through the robot's lag.
        slow = self.measure_ramp()
        client = dynamic_reconfigure.client.Client('/RosAria', timeout=15)
        client.update_configuration({'trans_accel': 0.5})
        self.assertTrue(wait_for(
            lambda: doubles(self.update)['trans_accel'] == 0.5, 10))
        # 0 or less leaves the firmware as it is.
        client.update_configuration({'trans_accel': 0.0})
        self.assertTrue(wait_for(
            lambda: doubles(self.update)['trans_accel'] == 0.0, 10))
        fast = self.measure_ramp()
        self.drive(0.0, 0.5)
        print('speed 10 samples into a 0.6 m/s command: %.4f m/s at 0.3 m/s^2, '
              '%.4f m/s at 0.5 m/s^2' % (slow, fast))
        sys.stdout.flush()
        # Below the ramp itself (the robot lags it), and 5/3 of the slow one
        # (a linear robot on a ramp from rest scales with the ramp's slope).
        self.assertLess(slow, 0.3 * 1.0)
        self.assertGreater(slow, 0.1)
        self.assertAlmostEqual(fast / slow, 0.5 / 0.3, delta=0.02)
        self.assertLess(fast, 0.5 * 1.0)

if __name__ == '__main__':
    rospy.init_node('sim_firmware_limits_test')
    rostest.rosrun(PKG, 'sim_firmware_limits', SimFirmwareLimits, sys.argv)
