#!/usr/bin/python3
"""roslaunch nasmc identify.launch sim:=true, as a user runs it: the
simulated Pioneer 2 with computer (config/scenarios/identification/) on the
identification trajectory for 60 s of simulated time at 10x (divided by
NASMC_TEST_SLOWDOWN), recorded and identified by nasmc_identify, which
ends the launch.

Asserts: the launch ends by itself with status 0; the bag is there; the
snippet written to `out` has oracle.theta and adaptive.theta_init (six
finite numbers each) and pid gains, and its th1, th2, th4, th6 are within
5 % of the simulated robot's."""
import math
import os
import socket
import subprocess
import tempfile
import unittest

import rostest
import yaml

TRUE_THETA = [0.3037, 0.2768, -0.0004018, 0.9835, 0.003818, 1.0725]  # p2_with_computer


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


class IdentifyLaunch(unittest.TestCase):
    def test_launch(self):
        work = tempfile.mkdtemp(prefix='nasmc-identify-launch-')
        bag = os.path.join(work, 'identify.bag')
        out = os.path.join(work, 'identify.yaml')
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
        log = open(os.path.join(work, 'launch.log'), 'w+')
        # identify.launch's default 10x; slower nodes (the sanitized stage)
        # get a slower robot, as in the other rostests. At 20x, beside a
        # build, the node read odometry late and theta1 came out 5.7-9.3 % low
        rate = 10.0 / float(os.environ.get('NASMC_TEST_SLOWDOWN', '1'))
        proc = subprocess.Popen(
            ['roslaunch', '-p', str(port), 'nasmc', 'identify.launch', 'sim:=true',
             'real_time_factor:=%g' % rate, 'duration:=60', 'output:=screen',
             'bag:=' + bag, 'out:=' + out],
            stdout=log, stderr=subprocess.STDOUT, env=env)
        try:
            code = proc.wait(timeout=150)
        except subprocess.TimeoutExpired:
            proc.terminate()
            proc.wait(20)
            code = None
        log.seek(0)
        text = log.read()
        self.assertIsNotNone(code, 'the launch did not end:\n' + text[-3000:])
        self.assertEqual(0, code, text[-3000:])
        self.assertTrue(os.path.getsize(bag) > 0, text[-3000:])
        with open(out) as f:
            snippet = yaml.safe_load(f)
        theta = snippet['oracle']['theta']
        self.assertEqual(6, len(theta))
        self.assertEqual(theta, snippet['adaptive']['theta_init'])
        self.assertTrue(all(math.isfinite(v) for v in theta), theta)
        self.assertIn('pid', snippet)
        for i in (0, 1, 3, 5):
            self.assertLess(abs(theta[i] - TRUE_THETA[i]), 0.05 * abs(TRUE_THETA[i]),
                            'theta%d %.5f against %.5f' % (i + 1, theta[i], TRUE_THETA[i]))


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'identify_launch', IdentifyLaunch)
