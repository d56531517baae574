#!/usr/bin/python3
"""The tracking supervisor of nasmc_node, with faults the simulated robot
(pioneer_sim_node as RosAria, owning /clock at 10x) applies on request.

1. A stuck left wheel in the middle of the pentagon: the control point
   leaves the path; within ~max_error_duration (1 s) of the error passing
   ~max_position_error (0.5 m) the node stops (~state MODE_SUPERVISOR_STOP,
   SUPERVISOR_POSITION_ERROR, an ERROR on /rosout) and sends only zero until
   ~start, which with the wheel free brings the robot back onto the path.
2. The robot pushed sideways off the path at 0.5 m/s: stopped likewise.
3. The robot moved 0.6 m sideways at once (~fault/pose_jump; its odometry
   jumps too): the odometry jump check (~on_odometry_reset stop) stops it
   on the next sample (FAULT_POSE_JUMP), zero commands until ~start, and
   after ~start it tracks on from the re-anchored frame.
4. After ~stop, the robot pushed forwards at 0.3 m/s (its encoders turn):
   "moving while commanded zero", SUPERVISOR_MOVING, within the braking
   allowance plus 1 s. The disturbed pentagon's speed bias (0.01 m/s per
   sample) makes this robot creep at about 0.1 m/s under a zero command,
   beyond the default ~max_idle_speed of 0.05 m/s: the test sets 0.15 m/s,
   so that the creep is not taken for the push.
"""
import math
import os
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D, Twist
from rosgraph_msgs.msg import Log
from std_msgs.msg import String
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'
BOUND = 0.5      # ~max_position_error [m]
DURATION = 1.0   # ~max_error_duration [s]


class Supervisor(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('supervisor_test')
        cls.errors = []
        rospy.Subscriber('/rosout', Log, cls.on_log, queue_size=1000)
        cls.rec = faultlib.Recorder('/RosAria/cmd_vel', '/nasmc_node/state',
                                    '/RosAria/pose')
        cls.stuck = rospy.Publisher('/RosAria/fault/stuck_wheel', String,
                                    queue_size=5, latch=True)
        cls.push = rospy.Publisher('/RosAria/fault/push', Twist, queue_size=5,
                                   latch=True)
        cls.jump = rospy.Publisher('/RosAria/fault/pose_jump', Pose2D, queue_size=5)
        cls.sim = faultlib.start_simulator('RosAria', {
            'scenario_file': SCENARIO, 'publish_clock': True,
            'real_time_factor': 10.0, 'wait_for_command': 1.0})
        cls.node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'},
            params={'trigger': 'odometry', 'max_position_error': BOUND,
                    'max_error_duration': DURATION,
                    'max_idle_speed': [0.15, 0.3]})
        cls.speed_limit = faultlib.limits()[0][0]

    @classmethod
    def tearDownClass(cls):
        cls.node.stop()
        cls.sim.stop()

    @classmethod
    def on_log(cls, msg):
        if msg.name.endswith('nasmc_node') and msg.level >= Log.ERROR:
            cls.errors.append(msg.msg)

    def now(self):
        return rospy.Time.now().to_sec()

    def wait_sim(self, seconds, wall=60):
        end = self.now() + seconds
        self.assertTrue(faultlib.wait_for(lambda: self.now() >= end, wall))

    def wait_state(self, condition, wall=60):
        found = []

        def check():
            found[:] = [s for s in self.rec.snapshot()[1] if condition(s)]
            return bool(found)
        self.assertTrue(faultlib.wait_for(check, wall),
                        'state not reached:\n' + self.node.text()[-3000:])
        return found[0]

    def call(self, service):
        rospy.wait_for_service('/nasmc_node/' + service, 10)
        self.assertTrue(rospy.ServiceProxy('/nasmc_node/' + service, Trigger)().success)

    def check_stop(self, since, label):
        """The first supervisor stop after `since`: when it came, against
        when the error first passed the bound; zero commands after it."""
        stop = self.wait_state(lambda s: s.header.stamp.to_sec() > since and
                               s.mode == s.MODE_SUPERVISOR_STOP)
        t_stop = stop.header.stamp.to_sec()
        running = [s for s in self.rec.snapshot()[1]
                   if since < s.header.stamp.to_sec() < t_stop and s.mode == s.MODE_RUNNING]
        over = [s for s in running if s.position_error > BOUND]
        self.assertTrue(over, '%s: stopped without an error beyond the bound' % label)
        t_over = over[0].header.stamp.to_sec()
        worst = max(s.position_error for s in running)
        # One sample to see it, one for the ~state of the stop.
        self.assertLessEqual(t_stop - t_over, DURATION + 2 * faultlib.T0 + 1e-6, label)
        self.assertGreaterEqual(t_stop - t_over, DURATION - 1e-6, label)
        # In that time the robot can go at most its speed limit plus the
        # reference's 0.2 m/s farther.
        self.assertLessEqual(worst, BOUND + (self.speed_limit + 0.2) *
                             (DURATION + 2 * faultlib.T0), label)
        self.assertEqual(stop.SUPERVISOR_POSITION_ERROR, stop.supervisor_trip, label)
        self.assertIn('farther than', stop.stop_reason)
        self.wait_sim(3.0)
        commands = [c for c in self.rec.snapshot()[0] if c[0] > t_stop + faultlib.T0]
        self.assertTrue(commands, label)
        self.assertEqual([], [c for c in commands if c[1] != 0 or c[2] != 0], label)
        states = [s for s in self.rec.snapshot()[1] if s.header.stamp.to_sec() > t_stop]
        self.assertEqual([], [s.mode for s in states if s.mode != s.MODE_SUPERVISOR_STOP],
                         label)
        self.assertTrue(any('tracking supervisor' in e for e in self.errors), label)
        rospy.loginfo('%s: error passed %.2f m at %.2f s, stop at %.2f s, worst %.3f m',
                      label, BOUND, t_over, t_stop, worst)
        return t_stop, worst

    def recover(self, label):
        """~start: the robot comes back without another stop."""
        start = self.now()
        self.call('start')
        self.wait_sim(20.0)
        states = [s for s in self.rec.snapshot()[1] if s.header.stamp.to_sec() > start + 0.2]
        self.assertEqual([], [s for s in states if s.mode == s.MODE_SUPERVISOR_STOP], label)
        last = [s.position_error for s in states[-20:] if s.mode == s.MODE_RUNNING]
        self.assertTrue(last, label)
        self.assertLess(max(last), 0.1, label)

    def test_supervisor(self):
        self.wait_state(lambda s: s.trajectory_time >= 8.0 and s.mode == s.MODE_RUNNING)
        self.assertEqual([], [s for s in self.rec.snapshot()[1]
                              if s.mode == s.MODE_SUPERVISOR_STOP])

        # 1. A stuck wheel.
        since = self.now()
        self.stuck.publish(String(data='left'))
        self.check_stop(since, 'stuck wheel')
        self.stuck.publish(String(data='none'))
        self.recover('after the stuck wheel')

        # 2. Pushed sideways off the path.
        since = self.now()
        odom = self.rec.snapshot()[2][-1][1]
        yaw = faultlib.yaw_of(odom)
        side = Twist()
        side.linear.x = -0.5 * math.sin(yaw)
        side.linear.y = 0.5 * math.cos(yaw)
        self.push.publish(side)
        self.check_stop(since, 'pushed off the path')
        self.push.publish(Twist())
        self.recover('after the push')

        # 3. Moved at once: the odometry jump check stops it.
        odom = self.rec.snapshot()[2][-1][1]
        yaw = faultlib.yaw_of(odom)
        self.assertTrue(faultlib.wait_for(lambda: self.jump.get_num_connections() > 0, 10))
        jumped_at = self.now()
        self.jump.publish(Pose2D(x=-0.6 * math.sin(yaw), y=0.6 * math.cos(yaw), theta=0.0))
        stop = self.wait_state(lambda s: s.header.stamp.to_sec() > jumped_at and
                               s.odometry_fault == s.FAULT_POSE_JUMP)
        self.assertEqual(stop.MODE_IDLE, stop.mode)
        self.assertLessEqual(stop.header.stamp.to_sec() - jumped_at, 3 * faultlib.T0)
        self.wait_sim(2.0)
        t_stop = stop.header.stamp.to_sec()
        commands = [c for c in self.rec.snapshot()[0] if c[0] > t_stop + faultlib.T0]
        self.assertEqual([], [c for c in commands if c[1] != 0 or c[2] != 0])
        self.recover('after the pose jump')

        # 4. Stopped, then pushed forwards: moving while commanded zero.
        since = self.now()
        self.call('stop')
        self.wait_sim(3.0)
        self.assertEqual([], [s for s in self.rec.snapshot()[1]
                              if s.header.stamp.to_sec() > since and
                              s.supervisor_trip == s.SUPERVISOR_MOVING])
        odom = self.rec.snapshot()[2][-1][1]
        yaw = faultlib.yaw_of(odom)
        forward = Twist()
        forward.linear.x = 0.3 * math.cos(yaw)
        forward.linear.y = 0.3 * math.sin(yaw)
        pushed_at = self.now()
        self.push.publish(forward)
        stop = self.wait_state(lambda s: s.header.stamp.to_sec() > pushed_at and
                               s.supervisor_trip == s.SUPERVISOR_MOVING)
        self.push.publish(Twist())
        self.assertEqual(stop.MODE_SUPERVISOR_STOP, stop.mode)
        self.assertIn('moves at', stop.stop_reason)
        # Braking allowance 0.5 s (the robot was at rest) plus 1 s moving,
        # plus a sample for the push to show and one for ~state.
        self.assertLessEqual(stop.header.stamp.to_sec() - pushed_at,
                             0.5 + DURATION + 3 * faultlib.T0)


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'supervisor', Supervisor)
