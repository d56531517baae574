#!/usr/bin/python3
"""telemetry_t.step_time is the measured duration of the control step, from
nasmc_node as from nasmc_sim: both logs are recorded with lcm-logger and
decoded with the lcm-gen Python class nasmc-plot uses.

For each source: every message's step_time is finite, > 0 and below 10 ms
(a step takes microseconds; T0 is 100 ms), although the run covers many
seconds of trajectory time (a field carrying the time would exceed that
within 0.01 s); and it is not the same value on every step."""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'ros',
                                'faults'))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'
NODE_URL = 'udpm://239.255.76.67:7753?ttl=0'
SIM_URL = 'udpm://239.255.76.67:7754?ttl=0'


class Logger(object):
    def __init__(self, url, path):
        self.proc = subprocess.Popen(['lcm-logger', '--lcm-url=' + url, '-f', path],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        time.sleep(0.5)  # subscribed before anything is sent

    def stop(self):
        self.proc.terminate()
        self.proc.wait(10)


class StepTimeField(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('step_time_field_test')
        cls.telemetry_t = faultlib.telemetry_type()
        cls.dir = tempfile.mkdtemp(prefix='nasmc-step-time-')

    def decode(self, path):
        events, _ = faultlib.read_event_log(path)
        return [self.telemetry_t.decode(data) for _, _, _, data in events]

    def check(self, messages, label, min_span):
        self.assertGreater(len(messages), 20, label)
        times = [m.utime * 1e-6 for m in messages]
        self.assertGreater(max(times) - min(times), min_span, label)
        steps = [m.step_time for m in messages]
        bad = [s for s in steps if not (math.isfinite(s) and 0 < s < 0.01)]
        self.assertEqual([], bad[:10], '%s: step_time not a step duration' % label)
        self.assertGreater(len(set(steps)), 1, label)
        rospy.loginfo('%s: %d messages over %.1f s, step_time median %.1f us, max %.1f us',
                      label, len(steps), max(times) - min(times),
                      1e6 * sorted(steps)[len(steps) // 2], 1e6 * max(steps))

    def test_simulator(self):
        path = os.path.join(self.dir, 'sim.lcmlog')
        logger = Logger(SIM_URL, path)
        try:
            subprocess.run([faultlib.binary('nasmc_sim'), '--scenario', SCENARIO,
                            '--controller', 'nasmc', '--lcm', SIM_URL],
                           stdout=subprocess.DEVNULL, check=True, timeout=120)
            time.sleep(0.5)
        finally:
            logger.stop()
        self.check(self.decode(path), 'nasmc_sim', 10.0)

    def test_node(self):
        path = os.path.join(self.dir, 'node.lcmlog')
        logger = Logger(NODE_URL, path)
        sim = faultlib.start_simulator('RosAria', {
            'scenario_file': SCENARIO, 'publish_clock': True, 'real_time_factor': 10.0})
        node = faultlib.start_controller(
            remaps={'odom': '/RosAria/pose', 'cmd_vel': '/RosAria/cmd_vel'},
            params={'telemetry': True, 'lcm_url': NODE_URL})
        try:
            self.assertTrue(faultlib.wait_for(lambda: rospy.Time.now().to_sec() > 15.0, 60),
                            node.text()[-3000:])
        finally:
            node.stop()
            sim.stop()
            logger.stop()
        self.check(self.decode(path), 'nasmc_node', 5.0)


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'step_time_field', StepTimeField)
