#!/usr/bin/python3
"""The robot driver (pioneer_sim_node as RosAria) is killed with SIGKILL in
the middle of the disturbed pentagon and started again 3 s later.

The test owns /clock (so time goes on while the driver is gone) and starts
both nodes itself. While the driver is gone, odometry goes stale and every
command must be zero, with ~state saying FAULT_STALE. After the restart the
node must be running again within 1 s, no command may step by more than the
acceleration limit max_accel T0 (the rate limit restarts from zero), and
tracking returns to the bound of the uninterrupted run.

The node steps on each odometry message (~trigger odometry): this test's
/clock and the timer-driven simulator give the two timers a random phase,
which with the timer trigger would make the tracking error of a run depend
on that phase. Staleness is still detected by the node's timer.

In the first case the restarted driver starts from the pose the old one
reported last (its ~initial_pose). In the second it starts over at the
origin, as RosAria does: a pose jump. With ~on_odometry_reset reanchor the
node maps the new odometry frame onto the old one and tracks on: no lunge
(no command beyond the limits, the error stays small) and tracking within
the same bound. (The stop mode is tested through RosAria itself, in
test/ros/amrisim/test_amrisim_driver.py.)"""
import math
import signal
import sys
import os
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'


class DriverRestart(unittest.TestCase):
    def kill_and_restart(self, outage, node_params, restart_pose):
        """30 s of tracking, the driver killed with SIGKILL, `outage` s of
        /clock without it, started again at restart_pose(last odometry),
        30 s more. Returns what the test needs to judge it."""
        rospy.init_node('driver_restart_test')
        clock = faultlib.ClockDriver(start=1.0, step=0.01, real_time_factor=5.0)
        rec = faultlib.Recorder('/RosAria/cmd_vel', '/nasmc_node/state',
                                '/RosAria/pose')
        sim_params = {'scenario_file': SCENARIO, 'publish_clock': False}
        sim = faultlib.start_simulator('RosAria', sim_params)
        params = {'trigger': 'odometry'}
        params.update(node_params)
        node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'},
            params=params)
        run = {}
        try:
            self.assertTrue(faultlib.wait_for(
                lambda: any(s.trajectory_time >= 30.0 for s in rec.snapshot()[1]),
                60), 'the node did not track for 30 s:\n' + node.text()[-3000:])
            run['before'] = faultlib.rms_error(rec.snapshot()[1], 10, 30)
            sim.send(signal.SIGKILL)
            sim.wait()
            killed_at = clock.time()
            run['last_odom'] = rec.snapshot()[2][-1][1]
            self.assertTrue(clock.wait_until(killed_at + outage))
            sim_params['initial_pose'] = restart_pose(run['last_odom'])
            restarted_at = clock.time()
            sim = faultlib.start_simulator('RosAria', sim_params)
            self.assertTrue(faultlib.wait_for(
                lambda: any(o[1].header.stamp.to_sec() > restarted_at
                            for o in rec.snapshot()[2]), 30),
                'the restarted driver sent no odometry')
            run['first_new'] = min(o[1].header.stamp.to_sec() for o in rec.snapshot()[2]
                                   if o[1].header.stamp.to_sec() > restarted_at)
            self.assertTrue(clock.wait_until(run['first_new'] + 30.0, 90))
        finally:
            run['code'] = node.stop()
            sim.stop()
            clock.close()
        run['commands'], run['states'], _ = rec.snapshot()
        run['text'] = node.text()
        return run

    def test_driver_dies_and_comes_back(self):
        def same_pose(odom):
            return [odom.pose.pose.position.x, odom.pose.pose.position.y,
                    faultlib.yaw_of(odom)]
        run = self.kill_and_restart(3.0, {'on_odometry_reset': 'stop'}, same_pose)
        max_speed, max_accel, t0 = faultlib.limits()
        timeout = rospy.get_param('/nasmc_node/odom_timeout')
        commands, states, text, code = run['commands'], run['states'], run['text'], run['code']
        rms_before, max_before, n_before = run['before']
        last_stamp = run['last_odom'].header.stamp.to_sec()
        first_new = run['first_new']
        self.assertEqual(0, code, text[-3000:])

        # While the driver is gone: zero once the odometry is stale.
        gone = [c for c in commands
                if last_stamp + timeout + 2 * t0 < c[0] < first_new]
        self.assertGreater(len(gone), 15, 'too few commands during the outage')
        moving = [c for c in gone if (c[1], c[2]) != (0.0, 0.0)]
        self.assertEqual([], moving, 'moving while the driver was gone')
        stale = [s for s in states
                 if last_stamp + timeout + 2 * t0 < s.header.stamp.to_sec() < first_new]
        self.assertTrue(stale and all(
            s.mode == s.MODE_ODOMETRY_FAULT and s.odometry_fault == s.FAULT_STALE
            for s in stale), 'the outage was not reported as stale odometry')
        self.assertIn('limit ~odom_timeout', text)

        # Back within 1 s of the first new odometry.
        resumed = [s.header.stamp.to_sec() for s in states
                   if s.mode == s.MODE_RUNNING and s.header.stamp.to_sec() >= first_new]
        self.assertTrue(resumed and resumed[0] - first_new <= 1.0,
                        'not running within 1 s of the restart')

        # No command beyond the limits, no step beyond max_accel T0.
        problems = faultlib.command_violations(commands, max_speed, max_accel, t0)
        self.assertEqual([], problems[:10])
        after_restart = [c for c in commands if c[0] >= first_new]
        first_moving = next(c for c in after_restart if (c[1], c[2]) != (0.0, 0.0))
        for i, a in enumerate(max_accel):
            self.assertLessEqual(abs(first_moving[1 + i]), a * t0 + 1e-9)

        # Tracking after the restart: the trajectory time at the restart + 10 s
        # onwards, within the bound of the uninterrupted part.
        traj_at_restart = min(s.trajectory_time for s in states
                              if s.mode == s.MODE_RUNNING and
                              s.header.stamp.to_sec() >= first_new)
        rms_after, max_after, n_after = faultlib.rms_error(
            states, traj_at_restart + 10, traj_at_restart + 30)
        print('before the kill: RMS %.4f m (max %.4f m, %d steps); after the '
              'restart: RMS %.4f m (max %.4f m, %d steps); outage %.2f s, '
              '%d zero commands; resumed %.2f s after the first new odometry; '
              'first command %r' % (rms_before, max_before, n_before, rms_after,
                                    max_after, n_after, first_new - last_stamp,
                                    len(gone), resumed[0] - first_new,
                                    first_moving[1:]))
        self.assertGreater(n_after, 150)
        self.assertLess(rms_before, 0.05)
        self.assertLess(rms_after, 0.05)

    def test_driver_restarts_at_the_origin(self):
        run = self.kill_and_restart(2.0, {'on_odometry_reset': 'reanchor'},
                                    lambda odom: [0.0, 0.0, 0.0])
        max_speed, max_accel, t0 = faultlib.limits()
        commands, states, text, code = run['commands'], run['states'], run['text'], run['code']
        rms_before = run['before'][0]
        last = run['last_odom'].pose.pose.position
        first_new = run['first_new']
        self.assertEqual(0, code, text[-3000:])
        self.assertGreater(math.hypot(last.x, last.y), 0.5,
                           'the robot was too near the origin for a jump to show')
        self.assertIn('odometry jumped', text)
        self.assertIn('tracking goes on (~on_odometry_reset reanchor)', text)
        after = [s for s in states if s.header.stamp.to_sec() >= first_new and
                 s.mode == s.MODE_RUNNING]
        self.assertTrue(after and after[0].header.stamp.to_sec() - first_new <= 1.0,
                        'not running within 1 s of the restart')
        worst = max(s.position_error for s in after)
        self.assertLess(worst, 0.1, 'a lunge: the error reached %.3f m' % worst)
        problems = faultlib.command_violations(commands, max_speed, max_accel, t0)
        self.assertEqual([], problems[:10])
        traj_at_restart = after[0].trajectory_time
        rms_after, max_after, n_after = faultlib.rms_error(
            states, traj_at_restart + 10, traj_at_restart + 30)
        print('restart at the origin from (%.2f, %.2f): error after it at most %.4f m; '
              'RMS before %.4f m, after %.4f m (%d steps)'
              % (last.x, last.y, worst, rms_before, rms_after, n_after))
        self.assertGreater(n_after, 150)
        self.assertLess(rms_after, 0.05)


if __name__ == '__main__':
    rostest.rosrun(faultlib.PKG, 'driver_restart', DriverRestart)
