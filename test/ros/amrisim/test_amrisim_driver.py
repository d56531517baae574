#!/usr/bin/python3
"""nasmc_node against the real driver: RosAria connected to AMRISim's
emulated Pioneer 3-DX firmware, on the paper's pentagon, in real time.

One session, in order (each step is a test; they share the processes):
  motors       RosAria's motors are switched off before nasmc_node starts;
               the node calls RosAria/enable_motors and motors_state says so.
  limits       the node reads the firmware's acceleration limits from RosAria
               (the dflt of parameter_descriptions: 0.3 m/s^2 and 100 deg/s^2
               for AMRISim's p3dx) and runs with them.
  reconfigure  trans_accel and trans_decel set to 0.5 through RosAria's
               set_parameters reach the node's limits (it takes the tighter of
               the two for its one limit per channel).
  restart      RosAria killed and started again: AMRISim gives the new
               connection a fresh robot, so odometry is back at the origin.
               The node sees the pose jump and stops (~on_odometry_reset
               stop): zero commands, FAULT_POSE_JUMP, the robot stays put;
               after ~start it tracks on without a lunge.
  watchdog     nasmc_node killed with SIGKILL while the robot drives: RosAria's
               0.6 s command watchdog stops the robot.
  telemetry    the LCM log of the whole session (lcm-logger beside the node)
               has contiguous sequence numbers from 0, one per step.
  shutdown     SIGINT to scripts/nasmc-amrisim (what roslaunch sends) ends
               AMRISim, which ignores it itself: the port closes, no AMRISim
               process is left and its temporary folder (the Stage world
               file in it) is gone.
"""
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from std_msgs.msg import Bool
from std_srvs.srv import Empty, Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import amrisimlib  # noqa: E402
from amrisimlib import faultlib  # noqa: E402

FIRST_PORT = 8231     # AMRISim: this test's own, or the next free one
LCM_URL = 'udpm://239.255.76.67:7731?ttl=0'
CHANNEL = 'NASMC_TELEMETRY'
FIRMWARE_ACCEL = (0.3, math.radians(100))  # AMRISim p3dx
WATCHDOG = 0.6        # [s] RosAria's fixed cmd_vel timeout


class Session(object):
    pass


S = Session()


def state_topic():
    return '/nasmc_node/state'


class AmrisimDriver(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('amrisim_driver_test')
        S.workdir = tempfile.mkdtemp(prefix='nasmc-amrisim-driver-')
        S.logger = faultlib.Process(
            [os.path.join(faultlib.PKG_DIR, 'scripts', 'nasmc-lcm-logger'),
             '--lcm-url=' + LCM_URL, '--dir=' + S.workdir, '--prefix=session'], 'logger')
        assert faultlib.wait_for(lambda: os.listdir(S.workdir), 10), S.logger.text()
        S.log_path = os.path.join(S.workdir, os.listdir(S.workdir)[0])
        S.port = amrisimlib.free_port(FIRST_PORT)
        S.amrisim = amrisimlib.start_amrisim(S.port)
        S.rosaria = amrisimlib.start_rosaria(S.port)
        S.node = None
        S.motors = []
        rospy.Subscriber('/RosAria/motors_state', Bool,
                         lambda m: S.motors.append((time.time(), m.data)), queue_size=100)
        S.rec = faultlib.Recorder('/RosAria/cmd_vel', state_topic(), '/RosAria/pose')
        # What the nodes log, live (their stdout is buffered until they exit).
        S.logs = []
        rospy.Subscriber('/rosout', Log, lambda m: S.logs.append((m.name, m.msg)),
                         queue_size=1000)

    @classmethod
    def tearDownClass(cls):
        amrisimlib.stop_all(S.node, S.rosaria, S.amrisim)
        S.logger.stop(signal.SIGINT)
        shutil.rmtree(S.workdir, ignore_errors=True)

    def logged(self, node, text):
        return any(name == node and text in msg for name, msg in list(S.logs))

    def odometry_after(self, wall):
        return [o for o in S.rec.snapshot()[2] if o[0] >= wall]

    def test_1_motors(self):
        self.assertTrue(faultlib.wait_for(
            lambda: self.odometry_after(0), 30),
            'no odometry from RosAria:\n' + S.rosaria.text()[-3000:])
        rospy.wait_for_service('/RosAria/disable_motors', 10)
        rospy.ServiceProxy('/RosAria/disable_motors', Empty)()
        off_at = time.time()
        self.assertTrue(faultlib.wait_for(
            lambda: any(t > off_at and not on for t, on in S.motors), 5),
            'motors_state never said off after disable_motors')
        S.node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'},
            params={'driver': 'rosaria', 'driver_namespace': 'RosAria',
                    'enable_motors_service': 'RosAria/enable_motors',
                    'telemetry': True, 'lcm_url': LCM_URL, 'lcm_channel': CHANNEL})
        started = time.time()
        self.assertTrue(faultlib.wait_for(
            lambda: any(t > started and on for t, on in S.motors), 15),
            'motors_state never said on after nasmc_node started:\n' + S.node.text()[-3000:])

    def test_2_limits(self):
        def limits_seen():
            states = S.rec.snapshot()[1]
            return states and all(abs(states[-1].max_accel[i] - FIRMWARE_ACCEL[i]) < 1e-3
                                  for i in range(2))
        self.assertTrue(faultlib.wait_for(limits_seen, 15),
                        'the node does not run at the firmware limits %r:\n%s'
                        % (FIRMWARE_ACCEL, S.node.text()[-3000:]))
        # ~limits (latched) names where each limit came from.
        from nasmc.msg import DriveLimits
        limits = amrisimlib.wait_for_message('/nasmc_node/limits', DriveLimits, 10)
        self.assertIsNotNone(limits, 'no ~limits')
        self.assertIn('parameter_descriptions', limits.max_accel_source[0])
        self.assertIn('parameter_descriptions', limits.max_accel_source[1])

    def test_3_reconfigure(self):
        import dynamic_reconfigure.client
        client = dynamic_reconfigure.client.Client('/RosAria', timeout=10)
        client.update_configuration({'trans_accel': 0.5, 'trans_decel': 0.5})
        self.assertTrue(faultlib.wait_for(
            lambda: abs(S.rec.snapshot()[1][-1].max_accel[0] - 0.5) < 1e-3, 10),
            'trans_accel 0.5 set through RosAria did not reach the node:\n'
            + S.node.text()[-3000:])
        self.assertLess(abs(S.rec.snapshot()[1][-1].max_accel[1] - FIRMWARE_ACCEL[1]), 1e-3)
        self.assertTrue(self.logged('/RosAria', 'Setting TransAccel'))
        client.update_configuration({'trans_accel': FIRMWARE_ACCEL[0],
                                     'trans_decel': FIRMWARE_ACCEL[0]})
        self.assertTrue(faultlib.wait_for(
            lambda: abs(S.rec.snapshot()[1][-1].max_accel[0] - FIRMWARE_ACCEL[0]) < 1e-3, 10))
        client.close()

    def test_4_restart(self):
        self.assertTrue(faultlib.wait_for(
            lambda: S.rec.snapshot()[1][-1].trajectory_time >= 20.0, 40),
            'the node did not track for 20 s')
        states = S.rec.snapshot()[1]
        rms, worst, _ = faultlib.rms_error(states, 10, 20)
        self.assertLess(worst, 0.15, 'not tracking before the restart (RMS %.3f m)' % rms)
        last = S.rec.snapshot()[2][-1][1]
        self.assertGreater(math.hypot(last.pose.pose.position.x, last.pose.pose.position.y), 1.0,
                           'the robot is too near the origin for a restart to show')
        S.rosaria.stop(signal.SIGKILL)
        time.sleep(2.0)
        restarted = time.time()
        S.rosaria = amrisimlib.start_rosaria(S.port)
        self.assertTrue(faultlib.wait_for(lambda: self.odometry_after(restarted), 30),
                        'no odometry from the restarted RosAria:\n' + S.rosaria.text()[-3000:])
        first = self.odometry_after(restarted)[0][1]
        self.assertLess(math.hypot(first.pose.pose.position.x, first.pose.pose.position.y), 0.01,
                        'the restarted driver did not start over at the origin')
        self.assertTrue(faultlib.wait_for(
            lambda: S.rec.snapshot()[1][-1].odometry_fault ==
            S.rec.snapshot()[1][-1].FAULT_POSE_JUMP, 5),
            'the node did not report the pose jump:\n' + S.node.text()[-3000:])
        time.sleep(3.0)
        stopped = self.odometry_after(restarted)
        self.assertTrue(all(abs(amrisimlib.speed_of(o[1])[0]) < 0.005 for o in stopped),
                        'the robot moved after the restart, before ~start')
        commands = [c for c in S.rec.snapshot()[0] if c[0] >= rospy.Time.now().to_sec() - 2.5]
        self.assertTrue(commands and all(c[1:] == (0.0, 0.0) for c in commands),
                        'non-zero commands while stopped by the jump')
        self.assertTrue(self.logged('/nasmc_node', 'odometry jumped'))

        rospy.wait_for_service('/nasmc_node/start', 5)
        resumed = time.time()
        self.assertTrue(rospy.ServiceProxy('/nasmc_node/start', Trigger)().success)
        self.assertTrue(faultlib.wait_for(lambda: time.time() > resumed + 15.0, 20))
        after = [s for s in S.rec.snapshot()[1]
                 if s.mode == s.MODE_RUNNING and s.header.stamp.to_sec() >= resumed]
        self.assertGreater(len(after), 100, 'the node did not run again after ~start')
        worst = max(s.position_error for s in after)
        fastest = max(abs(s.u[0]) for s in after)
        # Starting from rest at 0.3 m/s^2 behind a reference moving at 0.2 m/s
        # costs about 0.2^2 / (2 0.3) + 0.2 (0.3 s of delay) = 0.13 m; a lunge
        # towards the old reference, over 1 m away, would cost metres.
        self.assertLess(worst, 0.25, 'a lunge after the restart: error up to %.3f m' % worst)
        self.assertLess(fastest, 0.35, 'a lunge after the restart: %.3f m/s' % fastest)
        print('restart: first odometry at (%.3f, %.3f); after ~start, error <= %.3f m, '
              '|v| <= %.3f m/s' % (first.pose.pose.position.x, first.pose.pose.position.y,
                                   worst, fastest))

    def test_5_watchdog(self):
        self.assertTrue(faultlib.wait_for(
            lambda: abs(amrisimlib.speed_of(S.rec.snapshot()[2][-1][1])[0]) > 0.1, 20),
            'the robot is not driving')
        S.node.stop(signal.SIGKILL)
        killed = time.time()
        v0 = abs(amrisimlib.speed_of(S.rec.snapshot()[2][-1][1])[0])
        # The watchdog fires 0.6 s after the last command; the firmware then
        # brakes at its limit, seen through up to 3 packets of delay (0.45 s).
        braking_by = WATCHDOG + 0.45
        still_by = braking_by + v0 / FIRMWARE_ACCEL[0] + 0.2
        self.assertTrue(faultlib.wait_for(lambda: time.time() > killed + still_by + 1.0, 10))
        odometry = self.odometry_after(killed)
        braking = [o[0] - killed for o in odometry
                   if abs(amrisimlib.speed_of(o[1])[0]) < v0 - 0.02]
        still = [o[0] - killed for o in odometry
                 if abs(amrisimlib.speed_of(o[1])[0]) < 1e-3 and
                 abs(amrisimlib.speed_of(o[1])[1]) < 1e-2]
        self.assertTrue(braking and still, 'the robot did not stop after nasmc_node was killed')
        self.assertLess(braking[0], braking_by, 'the robot began to brake only %.2f s after '
                        'the kill (allowed %.2f s)' % (braking[0], braking_by))
        self.assertLess(still[0], still_by, 'the robot stopped only %.2f s after the kill '
                        '(allowed %.2f s)' % (still[0], still_by))
        tail = [o for o in odometry if o[0] - killed >= still[0]]
        self.assertTrue(all(abs(amrisimlib.speed_of(o[1])[0]) < 1e-3 for o in tail),
                        'the robot moved again after stopping')
        print('watchdog: braking %.2f s and still %.2f s after SIGKILL from %.3f m/s '
              '(allowed %.2f s and %.2f s)' % (braking[0], still[0], v0, braking_by, still_by))

    def test_6_telemetry(self):
        time.sleep(0.5)
        telemetry_t = faultlib.telemetry_type()
        events, tail = faultlib.read_event_log(S.log_path)
        sequences = [telemetry_t.decode(e[3]).sequence for e in events if e[2] == CHANNEL]
        steps = sum(1 for s in S.rec.snapshot()[1] if s.mode == s.MODE_RUNNING)
        self.assertTrue(sequences, 'the telemetry log is empty')
        self.assertEqual(list(range(len(sequences))), sequences,
                         'telemetry sequence numbers not contiguous from 0')
        # SIGKILL loses what was queued: a few steps at most.
        self.assertGreaterEqual(len(sequences), steps - 5)
        print('telemetry: %d events, contiguous, for %d steps on ~state (torn tail %d bytes)'
              % (len(sequences), steps, tail))

    def test_7_shutdown(self):
        match = re.search(r'ready on port \d+ \(.*pid (\d+), temporary folder (\S+)\)',
                          S.amrisim.text())
        self.assertTrue(match, S.amrisim.text()[-2000:])
        pid, folder = int(match.group(1)), match.group(2)
        self.assertTrue(os.path.exists(os.path.join(
            folder, 'AMRISim-stage_world-%d.world' % pid)), 'no world file where expected')
        amrisimlib.stop_all(S.rosaria)
        S.rosaria = None
        self.assertEqual(0, S.amrisim.stop(signal.SIGINT, timeout=10.0), S.amrisim.text()[-2000:])
        S.amrisim = None
        self.assertFalse(amrisimlib.port_open(S.port), 'AMRISim still listens on %d' % S.port)
        left = subprocess.run(['pgrep', '-f', 'AMRISim.* -p %d ' % S.port],
                              stdout=subprocess.PIPE).stdout.decode().split()
        self.assertEqual([], left, 'AMRISim processes left')
        self.assertFalse(os.path.exists(folder), 'temporary folder %s left' % folder)


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'amrisim_driver', AmrisimDriver)
