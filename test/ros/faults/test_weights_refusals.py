#!/usr/bin/python3
"""~initial_weights_file that is missing, truncated or from another
configuration: nasmc_node exits non-zero before it sends any command, with
a message naming the file and the problem. (test/ros/test_node_lifecycle.py
already covers a file cut short without its checksum line, and that a file
saved by ~save_weights loads.)

Every damaged file here except the truncated ones carries a correct
checksum, so the refusal comes from the check it is about, not from the
checksum."""
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import faultlib  # noqa: E402

NEURONS = 5


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for byte in data:
        h ^= byte
        h = (h * 0x100000001b3) & 0xffffffffffffffff
    return h


def weights_text(version=1, neurons=NEURONS, w_f=None, w_g=(0.5, 0.5),
                 w_delta=None, rows=2, cols=NEURONS):
    w_f = w_f if w_f is not None else [0.01 * (i + 1) for i in range(rows * cols)]
    w_delta = (w_delta if w_delta is not None
               else [-0.01 * (i + 1) for i in range(rows * cols)])
    body = 'nasmc-weights %d\nneurons %d\n' % (version, neurons)
    body += 'w_f %d %d %s\n' % (rows, cols, ' '.join(repr(v) for v in w_f))
    body += 'w_g 2 %s\n' % ' '.join(repr(v) for v in w_g)
    body += 'w_delta %d %d %s\n' % (rows, cols, ' '.join(repr(v) for v in w_delta))
    return body + 'fnv1a64 %016x\n' % fnv1a64(body.encode())


class WeightsRefusals(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('weights_refusals_test')
        cls.dir = tempfile.mkdtemp(prefix='nasmc-weights-')
        cls.count = 0

    def run_node(self, path):
        WeightsRefusals.count += 1
        name = 'weights_case_%d' % self.count
        for key, value in rospy.get_param('/nasmc_node').items():
            rospy.set_param('/%s/%s' % (name, key), value)
        rospy.set_param('/%s/use_robot_description' % name, False)
        rospy.set_param('/%s/initial_weights_file' % name, path)
        proc = subprocess.run([faultlib.binary('nasmc_node'), '__name:=' + name],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              timeout=30)
        return proc.returncode, proc.stdout.decode(errors='replace')

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, 'w') as f:
            f.write(text)
        return path

    def assert_refused(self, path, *words):
        code, text = self.run_node(path)
        self.assertNotEqual(0, code, 'started with %s:\n%s' % (path, text))
        self.assertIn('cannot start', text)
        self.assertIn(path, text)
        for word in words:
            self.assertIn(word, text)
        self.assertNotIn('initial weights loaded', text)
        line = [l for l in text.splitlines() if 'cannot start' in l][0]
        print('%s -> exit %d: %s' % (os.path.basename(path), code,
                                     line.split('cannot start: ')[-1]
                                     .replace('\x1b[0m', '')))

    def test_the_valid_file_loads(self):
        """The generator below writes what the node reads: the refusals are
        about the damage, not about the format."""
        path = self.write('valid.txt', weights_text())
        rospy.set_param('/weights_valid', rospy.get_param('/nasmc_node'))
        rospy.set_param('/weights_valid/use_robot_description', False)
        rospy.set_param('/weights_valid/initial_weights_file', path)
        node = faultlib.Process([faultlib.binary('nasmc_node'),
                                 '__name:=weights_valid'], 'weights_valid')
        try:
            loaded = faultlib.wait_for(
                lambda: 'initial weights loaded' in node.text(), 20)
        finally:
            code = node.stop()
        self.assertTrue(loaded, node.text()[-2000:])
        self.assertEqual(0, code)

    def test_missing(self):
        self.assert_refused(os.path.join(self.dir, 'no_such_weights.txt'),
                            'cannot open weights file', 'No such file')

    def test_truncated_mid_line(self):
        text = weights_text()
        self.assert_refused(self.write('cut_mid_line.txt', text[:len(text) // 2]),
                            'checksum')

    def test_truncated_checksum(self):
        text = weights_text()
        self.assert_refused(self.write('cut_checksum.txt', text[:-6]),
                            'checksum mismatch')

    def test_empty(self):
        self.assert_refused(self.write('empty.txt', ''), 'checksum')

    def test_other_version(self):
        self.assert_refused(self.write('version2.txt', weights_text(version=2)),
                            'format version 2')

    def test_other_network_size(self):
        text = weights_text(neurons=7, cols=7)
        self.assert_refused(self.write('neurons7.txt', text),
                            'written for 7 neurons', 'controller has 5')

    def test_rows_of_the_wrong_size(self):
        self.assert_refused(self.write('w_f_2x4.txt', weights_text(cols=4)),
                            "'w_f' has the wrong size")

    def test_non_finite_weight(self):
        w_f = [0.01] * 10
        w_f[3] = float('nan')
        self.assert_refused(self.write('nan.txt', weights_text(w_f=w_f)),
                            'not a finite number')

    def test_g_hat_outside_the_settings(self):
        self.assert_refused(self.write('g_hat5.txt', weights_text(w_g=(5.0, 0.5))),
                            'g_hat outside [g_min, g_max]')

    def test_weights_outside_the_projection_set(self):
        # Rows of norm 67, as trained under projection.bound_f = 100; this
        # node has 50.
        w_f = [30.0] * 10
        self.assert_refused(self.write('bound100.txt', weights_text(w_f=w_f)),
                            'outside the projection bound')


if __name__ == '__main__':
    rostest.rosrun(faultlib.PKG, 'weights_refusals', WeightsRefusals)
