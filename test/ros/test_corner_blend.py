#!/usr/bin/python3
"""Corner blending in nasmc_node (corner_blend.test).

The node follows the nominal pentagon (2 m sides at 0.2 m/s from the
origin, first side along +x) with ~trajectory/corner_accel from the launch
arg. Checked:
  - ~reference_path, the path the node follows, cuts the first corner by
    Delta^2 / (8 corner_accel), Delta = 2 V sin 36 deg the velocity jump,
    and is on the sharp side half-way along it;
  - every ~state reference r_ref(k) is within that cut of the sharp
    pentagon at the same reference time, and some are at it (the corners
    are blended, not left sharp);
  - the robot tracks the blended path: RMS of ~state position_error after
    ~settle_time below ~rms_bound; against the sharp path (the pentagon
    as the user gave it) below ~sharp_rms_bound, both printed.
"""
import math
import threading
import unittest

import rospy
import rostest
from nasmc.msg import ControllerState
from nav_msgs.msg import Path

PKG = 'nasmc'
SIDE, SPEED = 2.0, 0.2


def sharp_pentagon(time):
    """The pentagon of config/node.yaml's trajectory, corners sharp."""
    s = math.fmod(SPEED * max(time, 0.0), 5 * SIDE)
    side = min(4, int(s // SIDE))
    x = y = 0.0
    for j in range(side):
        x += SIDE * math.cos(j * 2 * math.pi / 5)
        y += SIDE * math.sin(j * 2 * math.pi / 5)
    along = s - side * SIDE
    h = side * 2 * math.pi / 5
    return x + along * math.cos(h), y + along * math.sin(h)


class CornerBlendTest(unittest.TestCase):
    def test_node_follows_the_blended_pentagon(self):
        accel = rospy.get_param('~corner_accel')
        settle = rospy.get_param('~settle_time', 50.0)
        end = rospy.get_param('~end_time', 100.0)
        bound = rospy.get_param('~rms_bound', 0.005)
        sharp_bound = rospy.get_param('~sharp_rms_bound', 0.02)
        jump = 2 * SPEED * math.sin(math.pi / 5)
        cut = jump * jump / (8 * accel)
        lock = threading.Lock()
        states, paths = [], []

        def on_state(msg):
            with lock:
                states.append(msg)

        def on_path(msg):
            with lock:
                paths.append(msg)

        rospy.Subscriber('/nasmc_node/state', ControllerState, on_state, queue_size=2000)
        rospy.Subscriber('/nasmc_node/reference_path', Path, on_path)
        deadline = rospy.Time.now() + rospy.Duration(end + 60.0)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            with lock:
                if states and states[-1].trajectory_time >= end and paths:
                    break
            rospy.sleep(0.5)
        with lock:
            run = [s for s in states if s.mode == ControllerState.MODE_RUNNING]
            drawn = paths[-1] if paths else None
        self.assertIsNotNone(drawn, 'no ~reference_path')
        self.assertTrue(run and run[-1].trajectory_time >= end,
                        'reference time never reached %g s' % end)

        start = drawn.poses[0].header.stamp

        def drawn_at(time):
            for p in drawn.poses:
                if abs((p.header.stamp - start).to_sec() - time) < 1e-6:
                    return p.pose.position.x, p.pose.position.y
            self.fail('no ~reference_path pose at %g s' % time)

        corner = drawn_at(SIDE / SPEED)
        self.assertAlmostEqual(math.hypot(corner[0] - SIDE, corner[1]), cut, delta=1e-6)
        mid = drawn_at(0.5 * SIDE / SPEED)
        self.assertAlmostEqual(math.hypot(mid[0] - 1.0, mid[1]), 0.0, delta=1e-9)

        gaps = [math.hypot(s.reference[0] - sharp_pentagon(s.trajectory_time)[0],
                           s.reference[1] - sharp_pentagon(s.trajectory_time)[1]) for s in run]
        self.assertLessEqual(max(gaps), cut + 1e-6)
        self.assertGreater(max(gaps), 0.9 * cut)

        window = [s for s in run if settle <= s.trajectory_time <= end]
        self.assertGreater(len(window), 0.9 * (end - settle) / 0.1)
        rms = math.sqrt(sum(s.position_error ** 2 for s in window) / len(window))
        sharp = [math.hypot(s.control_point[0] - sharp_pentagon(s.trajectory_time)[0],
                            s.control_point[1] - sharp_pentagon(s.trajectory_time)[1])
                 for s in window]
        rms_sharp = math.sqrt(sum(e * e for e in sharp) / len(sharp))
        print('corner blend %.3f m/s^2 (cut %.1f mm): RMS error %.4f m against the blended '
              'path, %.4f m against the sharp one (max %.4f m), %d steps between %g and %g s'
              % (accel, 1e3 * cut, rms, rms_sharp, max(sharp), len(window), settle, end))
        self.assertLess(rms, bound)
        self.assertLess(rms_sharp, sharp_bound)


if __name__ == '__main__':
    rospy.init_node('test_corner_blend')
    rostest.rosrun(PKG, 'corner_blend', CornerBlendTest)
