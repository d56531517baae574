#!/usr/bin/python3
"""pioneer_sim_node's ~wait_for_command (sim_wait_for_command.test): the
simulator owns /clock at 20x and this test is its controller, answering each
odometry sample 50 ms of wall time late (1 s of simulated time at 20x, ten
samples). With ~wait_for_command the simulator holds the clock before the
next sample until the answer is in, so every answer is sent before /clock
reaches the next sample; with 0, the clock runs on and the answers lag."""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'faults'))
import faultlib  # noqa: E402

PKG = 'nasmc'
REPLY_DELAY = 0.05   # [wall s] per answer
ANSWERS = 40         # answers per case
T0 = 0.1             # [s] the simulated robot's sample time


class Controller(object):
    """Answers each pose with a command REPLY_DELAY wall seconds later and
    keeps, for each answer, the /clock when it went out minus the stamp of
    the pose it answers."""

    def __init__(self):
        self.lock = threading.Lock()
        self.lags = []
        self.cmd = rospy.Publisher('/RosAria/cmd_vel', Twist, queue_size=10)
        self.sub = rospy.Subscriber('/RosAria/pose', Odometry, self.on_pose, queue_size=1)

    def on_pose(self, msg):
        time.sleep(REPLY_DELAY)
        lag = rospy.get_rostime().to_sec() - msg.header.stamp.to_sec()
        self.cmd.publish(Twist())
        with self.lock:
            self.lags.append(lag)

    def answers(self):
        with self.lock:
            return list(self.lags)

    def close(self):
        self.sub.unregister()
        self.cmd.unregister()


class SimWaitForCommand(unittest.TestCase):
    def run_case(self, wait):
        controller = Controller()
        sim = faultlib.start_simulator('RosAria', {
            'publish_clock': True, 'real_time_factor': 20.0, 'wait_for_command': wait,
            'publish_tf': False, 'publish_joint_states': False})
        try:
            done = faultlib.wait_for(lambda: len(controller.answers()) >= ANSWERS, 60)
        finally:
            sim.stop()
            controller.close()
        self.assertTrue(done, 'only %d answers:\n%s' % (len(controller.answers()),
                                                         sim.text()[-2000:]))
        # The first answers can fall before the simulator's clock starts.
        return controller.answers()[5:ANSWERS]

    def test_clock_waits_for_each_answer(self):
        rospy.init_node('sim_wait_for_command_test')
        waited = self.run_case(2.0)
        free = self.run_case(0.0)
        print('answer lag (simulated s): waiting max %.3f, not waiting max %.3f' %
              (max(waited), max(free)))
        # Waiting: each answer goes out before /clock reaches the next sample.
        self.assertLess(max(waited), T0, waited)
        # Not waiting: 50 ms of wall time are 1 s at 20x (0.5 s with the
        # sanitized stage's NASMC_TEST_SLOWDOWN 2).
        self.assertGreater(max(free), 2 * T0, free)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'sim_wait_for_command', SimWaitForCommand)
