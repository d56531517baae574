#!/usr/bin/python3
"""The loggers of telemetry.launch and record.launch continue in a new piece
past log_split_mb, so no file grows with run time.

nasmc-lcm-logger --split-mb=1 while nasmc_sim publishes the 150 s runs of
its eight controllers (12000 messages, several MB): at least two pieces
PREFIX-DATE.lcmlog.00, .01, ..., none beyond 1 MB by more than one event,
every event in them complete, and together nearly every message sent (UDP
may drop a few). nasmc-bag-recorder --split-mb=1
--max-files=2 while 5 MB are published: only the newest two bags are kept,
each a readable bag."""
import glob
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from std_msgs.msg import String

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'ros',
                                'faults'))
import faultlib  # noqa: E402

SCENARIO = faultlib.PKG_DIR + '/config/scenarios/pentagon_disturbed.yaml'
URL = 'udpm://239.255.76.67:7755?ttl=0'
SCRIPTS = os.path.join(faultlib.PKG_DIR, 'scripts')


class LogPieces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('log_pieces_test')
        cls.dir = tempfile.mkdtemp(prefix='nasmc-log-pieces-')

    def stop(self, proc):
        proc.send_signal(signal.SIGINT)
        proc.wait(20)

    def test_lcm_log_pieces(self):
        logger = subprocess.Popen([os.path.join(SCRIPTS, 'nasmc-lcm-logger'),
                                   '--lcm-url=' + URL, '--dir=' + self.dir,
                                   '--prefix=lcm', '--split-mb=1'])
        time.sleep(1.0)
        try:
            out = subprocess.run([faultlib.binary('nasmc_sim'), '--scenario', SCENARIO,
                                  '--controller', 'all', '--lcm', URL],
                                 stdout=subprocess.DEVNULL, check=True, timeout=120)
            self.assertEqual(0, out.returncode)
            time.sleep(1.0)
        finally:
            self.stop(logger)
        pieces = sorted(glob.glob(os.path.join(self.dir, 'lcm-*.lcmlog.*')))
        self.assertGreaterEqual(len(pieces), 2, os.listdir(self.dir))
        telemetry_t = faultlib.telemetry_type()
        count = 0
        for piece in pieces:
            events, tail = faultlib.read_event_log(piece)
            self.assertEqual(0, tail, piece)
            largest = max(len(e[3]) for e in events) + 64
            self.assertLessEqual(os.path.getsize(piece), 1024 * 1024 + largest, piece)
            count += sum(1 for e in events if telemetry_t.decode(e[3]).utime >= 0)
        rospy.loginfo('%d pieces, %d messages', len(pieces), count)
        self.assertGreaterEqual(count, 0.95 * 8 * 1500)

    def test_bag_pieces(self):
        recorder = subprocess.Popen([os.path.join(SCRIPTS, 'nasmc-bag-recorder'),
                                     '--dir=' + self.dir, '--prefix=bag', '--split-mb=1',
                                     '--max-files=2', '/log_pieces_payload'])
        pub = rospy.Publisher('/log_pieces_payload', String, queue_size=100)
        try:
            self.assertTrue(faultlib.wait_for(lambda: pub.get_num_connections() > 0, 30))
            payload = 'x' * 100000
            for k in range(50):  # 5 MB
                pub.publish(String(data='%04d' % k + payload))
                time.sleep(0.02)
            time.sleep(1.0)
        finally:
            self.stop(recorder)
        # rosbag's recorder closes its last piece after the wrapper exits.
        self.assertTrue(faultlib.wait_for(
            lambda: not glob.glob(os.path.join(self.dir, 'bag-*.active')), 30),
            os.listdir(self.dir))
        bags = sorted(glob.glob(os.path.join(self.dir, 'bag-*.bag')))
        self.assertEqual(2, len(bags), os.listdir(self.dir))
        numbers = []
        for path in bags:
            with rosbag.Bag(path) as bag:
                numbers += [int(m.data[:4]) for _, m, _ in bag.read_messages()]
        self.assertTrue(numbers)
        self.assertEqual(49, max(numbers))   # the newest kept
        self.assertGreater(min(numbers), 0)  # the oldest pieces gone


if __name__ == '__main__':
    rostest.rosrun('nasmc', 'log_pieces', LogPieces)
