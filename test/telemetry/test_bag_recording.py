#!/usr/bin/python3
"""record:=true (bag_recording.test): a short fast simulated run of
sim.launch with telemetry:=true record:=true in namespace robot1 writes a
bag and an LCM log side by side with the same dated name, the bag holds the
robot's odometry, cmd_vel, ~state and /tf, and nasmc-plot reads the same
figures' data from both: the same runs and PNGs, and on the control steps
both files hold, the same values of every field they share."""
import glob
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rosgraph
import roslib.packages
import rospy
import rostest
from nasmc.msg import ControllerState

PKG = 'nasmc'
PKG_DIR = roslib.packages.get_pkg_dir(PKG)
NS = 'robot1'
PREFIX = 'bagtest'
LCM_URL = 'udpm://239.255.76.67:7743?ttl=0'  # this test's own port
STEPS = 50  # control steps both files must hold: 5 simulated s at T0 = 0.1 s
# Steps run after the recorder subscribed: it connects a few steps later.
RUN_STEPS = STEPS + 30
STATE_TOPIC = '/%s/nasmc_node/state' % NS
RECORDER = '/%s/nasmc_bag_recorder' % NS
SLOWDOWN = float(os.environ.get('NASMC_TEST_SLOWDOWN', '1'))
REAL_TIME_FACTOR = 10.0 / SLOWDOWN
# What the figures draw (fig3, fig4, fig5, sliding_surfaces, weights).
FIGURE_COLUMNS = ['x0', 'x1', 'x_ref0', 'x_ref1', 'u0', 'u1', 'point0',
                  'point1', 'ref_point0', 'ref_point1', 'pose_error0',
                  'pose_error1', 'S0', 'S1', 'Wg0', 'Wg1'] + [
    '%s%d_%d' % (w, i, j) for w in ('Wf', 'Wdelta')
    for i in range(2) for j in range(5)]


def read_dump(path):
    """nasmc-plot --dump table -> list of dicts (numbers as floats)."""
    with open(path) as f:
        header = f.readline().rstrip('\n').split('\t')
        rows = []
        for line in f:
            row = {}
            for key, cell in zip(header, line.rstrip('\n').split('\t')):
                try:
                    row[key] = float(cell)
                except ValueError:
                    row[key] = cell
            rows.append(row)
    return header, rows


class BagRecording(unittest.TestCase):
    def setUp(self):
        self.work = tempfile.mkdtemp(prefix='nasmc_bag_recording_')
        self.running_steps = 0

    def tearDown(self):
        shutil.rmtree(self.work, ignore_errors=True)

    def on_state(self, msg):
        if msg.mode == ControllerState.MODE_RUNNING:
            self.running_steps += 1

    def recorder_subscribed(self):
        """Whether rosbag record (it takes a wall second or two to start,
        so a fast run's first steps are in the LCM log only) listens."""
        try:
            _, subscribers, _ = rosgraph.Master('/bag_recording_test').getSystemState()
        except Exception:  # noqa: BLE001 (master busy: ask again)
            return False
        return any(topic == STATE_TOPIC and any(n.startswith(RECORDER) for n in nodes)
                   for topic, nodes in subscribers)

    def record_run(self):
        """sim.launch with both loggers until STEPS steps after the bag
        recorder subscribed, stopped with SIGINT as Ctrl-C stops it;
        returns the log directory and what roslaunch printed."""
        log_dir = os.path.join(self.work, 'logs')
        launch_log = open(os.path.join(self.work, 'roslaunch.log'), 'w+')
        launch = subprocess.Popen(
            ['roslaunch', PKG, 'sim.launch', 'ns:=' + NS, 'fast:=true',
             'real_time_factor:=%g' % REAL_TIME_FACTOR, 'telemetry:=true',
             'record:=true', 'lcm_url:=' + LCM_URL, 'log_dir:=' + log_dir,
             'log_prefix:=' + PREFIX, 'output:=screen'],
            stdout=launch_log, stderr=subprocess.STDOUT)
        sub = rospy.Subscriber(STATE_TOPIC, ControllerState,
                               self.on_state, queue_size=100)
        deadline = time.time() + 60
        while not self.recorder_subscribed() and time.time() < deadline \
                and launch.poll() is None:
            time.sleep(0.05)
        before = self.running_steps
        while self.running_steps < before + RUN_STEPS and time.time() < deadline \
                and launch.poll() is None:
            time.sleep(0.05)
        sub.unregister()
        steps = self.running_steps - before
        print('control steps before the recorder listened: %d' % before)
        if launch.poll() is None:
            launch.send_signal(signal.SIGINT)
            try:
                launch.wait(45)
            except subprocess.TimeoutExpired:
                launch.kill()
                launch.wait()
        launch_log.seek(0)
        text = launch_log.read()
        launch_log.close()
        self.assertGreaterEqual(steps, RUN_STEPS, 'only %d steps seen while '
                                'recording:\n%s' % (steps, text[-3000:]))
        return log_dir, text

    def plot(self, path, name, png):
        out = os.path.join(self.work, 'png_' + name)
        dump = os.path.join(self.work, name + '.tsv')
        result = subprocess.run(
            [sys.executable, os.path.join(PKG_DIR, 'scripts', 'nasmc-plot'),
             '--out', out, '--dump', dump, path] + ([] if png else ['--no-png']),
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            universal_newlines=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stdout)
        print('nasmc-plot %s:\n%s' % (name, result.stdout))
        header, rows = read_dump(dump)
        return header, rows, sorted(os.listdir(out)) if png else []

    def test_bag_and_lcm_log_give_the_same_figures(self):
        rospy.init_node('bag_recording_test')
        log_dir, text = self.record_run()
        bags = glob.glob(os.path.join(log_dir, PREFIX + '-*.bag'))
        logs = glob.glob(os.path.join(log_dir, PREFIX + '-*.lcmlog'))
        self.assertEqual(len(bags), 1, '%s:\n%s' % (os.listdir(log_dir)
                                                    if os.path.isdir(log_dir)
                                                    else 'no log dir',
                                                    text[-3000:]))
        self.assertEqual(len(logs), 1, os.listdir(log_dir))
        self.assertEqual(glob.glob(os.path.join(log_dir, '*.active')), [],
                         'the bag was not closed')
        # Same launch, same date: the names differ only in the extension.
        self.assertEqual(bags[0][:-len('.bag')], logs[0][:-len('.lcmlog')])

        with rosbag.Bag(bags[0]) as bag:
            topics = bag.get_type_and_topic_info().topics
        for topic, msg_type in (('/%s/RosAria/pose' % NS, 'nav_msgs/Odometry'),
                                ('/%s/RosAria/cmd_vel' % NS, 'geometry_msgs/Twist'),
                                ('/%s/nasmc_node/state' % NS, 'nasmc/ControllerState'),
                                ('/tf', 'tf2_msgs/TFMessage')):
            self.assertIn(topic, topics, sorted(topics))
            self.assertEqual(topics[topic].msg_type, msg_type)
            self.assertGreater(topics[topic].message_count, 0, topic)

        # The LCM log's figures are test_telemetry_tools' (drawing takes
        # seconds): the bag must give every one of them for an NA-SMC run.
        bag_header, bag_rows, bag_pngs = self.plot(bags[0], 'bag', True)
        lcm_header, lcm_rows, _ = self.plot(logs[0], 'lcm', False)
        self.assertEqual(bag_pngs, ['fig3_speeds_nasmc.png', 'fig4_path.png',
                                    'fig5_error_norm.png', 'sliding_surfaces.png',
                                    'weights_nasmc.png'])
        self.assertEqual({r['run'] for r in bag_rows}, {'nasmc'})
        self.assertEqual({r['run'] for r in lcm_rows}, {'nasmc'})

        # The control steps both hold, by sample time [us].
        bag_by_time = {int(r['utime']): r for r in bag_rows}
        lcm_by_time = {int(r['utime']): r for r in lcm_rows}
        self.assertEqual(len(bag_by_time), len(bag_rows), 'repeated stamps')
        common_times = sorted(set(bag_by_time) & set(lcm_by_time))
        print('control steps: bag %d, LCM log %d, both %d'
              % (len(bag_rows), len(lcm_rows), len(common_times)))
        self.assertGreaterEqual(len(common_times), STEPS)
        # Between the later start and the earlier end, each file holds every
        # step the other does (a lost datagram or two aside).
        first, last = common_times[0], common_times[-1]
        for name, times in (('bag', bag_by_time), ('LCM log', lcm_by_time)):
            inside = [t for t in times if first <= t <= last]
            self.assertLessEqual(len(inside) - len(common_times), 2,
                                 '%s: %d steps between %d and %d, %d in both'
                                 % (name, len(inside), first, last,
                                    len(common_times)))

        shared = [c for c in bag_header if c in lcm_header and c not in
                  ('run', 'channel', 'sequence', 'utime')]
        for column in FIGURE_COLUMNS:
            self.assertIn(column, shared)
        worst = 0.0
        for t in common_times:
            b, l = bag_by_time[t], lcm_by_time[t]
            for column in shared:
                scale = max(1.0, abs(l[column]))
                self.assertTrue(
                    math.isfinite(b[column]) and
                    abs(b[column] - l[column]) <= 1e-12 * scale,
                    '%s at utime %d: bag %r, LCM log %r'
                    % (column, t, b[column], l[column]))
                worst = max(worst, abs(b[column] - l[column]) / scale)
        print('%d shared columns, largest relative difference %g'
              % (len(shared), worst))
        # The weights adapt during the run: the comparison is not of zeros.
        self.assertTrue(any(bag_by_time[t]['Wf0_0'] != bag_by_time[common_times[0]]['Wf0_0']
                            for t in common_times))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'bag_recording', BagRecording)
