#!/usr/bin/python3
"""nasmc_node refuses to start on bad configuration, with a message that
names the problem; sends zero as its last command when stopped; refuses
invalid dynamic_reconfigure changes; its services stop, start and save
weights that a later start can load.

Each case starts the real nasmc_node binary under its own name/namespace,
with the parameters set beforehand on the test's master."""
import os
import signal
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
import roslib.packages
from std_srvs.srv import Trigger
import dynamic_reconfigure.client

PKG = 'nasmc'
URDF = os.path.join(roslib.packages.get_pkg_dir(PKG), 'urdf', 'pioneer2dx.urdf')


def node_binary():
    found = roslib.packages.find_node(PKG, 'nasmc_node')
    if not found:
        raise RuntimeError('nasmc_node is not built')
    return found[0]


def run_until_exit(args, timeout=20.0):
    """Runs nasmc_node; returns (exit code, stderr + stdout text)."""
    proc = subprocess.run([node_binary()] + args, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, timeout=timeout)
    return proc.returncode, proc.stdout.decode(errors='replace')


class NodeLifecycle(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('node_lifecycle_test')

    def assert_refused(self, args, *words):
        code, text = run_until_exit(args)
        self.assertNotEqual(0, code, 'node started although it should not:\n' + text)
        for word in words:
            self.assertIn(word, text, 'message does not name %r:\n%s' % (word, text))
        self.assertIn('cannot start', text)

    def test_bad_gain_value(self):
        rospy.set_param('/bad_gain/sliding/lambda', [-1.0, 1.0])
        rospy.set_param('/bad_gain/use_robot_description', False)
        self.assert_refused(['__name:=bad_gain'], 'lambda')

    def test_wrong_type(self):
        rospy.set_param('/wrong_type/kinematic/gain', 'fast')
        rospy.set_param('/wrong_type/use_robot_description', False)
        self.assert_refused(['__name:=wrong_type'], 'kinematic')

    def test_misspelt_parameter(self):
        rospy.set_param('/misspelt/sliding/lamda', 1.0)
        rospy.set_param('/misspelt/use_robot_description', False)
        self.assert_refused(['__name:=misspelt'], 'lamda')

    def test_unknown_controller(self):
        rospy.set_param('/unknown_controller/controller', 'magic')
        rospy.set_param('/unknown_controller/use_robot_description', False)
        self.assert_refused(['__name:=unknown_controller'], 'magic')

    def test_malformed_urdf(self):
        rospy.set_param('/broken_urdf/robot_description', '<robot name="p"><link name=')
        self.assert_refused(['__ns:=/broken_urdf', '__name:=nasmc_node'], 'URDF')

    def test_urdf_without_the_wheel_joints(self):
        with open(URDF) as f:
            xml = f.read().replace('left_wheel_joint', 'port_wheel_joint')
        rospy.set_param('/no_wheels/robot_description', xml)
        self.assert_refused(['__ns:=/no_wheels', '__name:=nasmc_node'],
                            "'left_wheel_joint'")

    def test_damaged_weights_file(self):
        with tempfile.NamedTemporaryFile('w', suffix='.txt', delete=False) as f:
            f.write('nasmc-weights 1\nneurons 5\nw_f 2 5 1 2 3\n')
            path = f.name
        rospy.set_param('/damaged_weights/initial_weights_file', path)
        rospy.set_param('/damaged_weights/use_robot_description', False)
        self.assert_refused(['__name:=damaged_weights'], path, 'checksum')
        os.unlink(path)

    def test_bad_trigger(self):
        rospy.set_param('/bad_trigger/trigger', 'sometimes')
        rospy.set_param('/bad_trigger/use_robot_description', False)
        self.assert_refused(['__name:=bad_trigger'], 'trigger')

    def test_bad_supervisor_and_diagnostics_parameters(self):
        rospy.set_param('/bad_supervisor/max_position_error', -0.5)
        rospy.set_param('/bad_supervisor/use_robot_description', False)
        self.assert_refused(['__name:=bad_supervisor'], '~max_position_error')
        rospy.set_param('/misspelt_threshold/diagnostics/rate_tolerence', 0.3)
        rospy.set_param('/misspelt_threshold/use_robot_description', False)
        self.assert_refused(['__name:=misspelt_threshold'], 'diagnostics/rate_tolerence')
        rospy.set_param('/bad_threshold/diagnostics/saturation_warn', 2.0)
        rospy.set_param('/bad_threshold/use_robot_description', False)
        self.assert_refused(['__name:=bad_threshold'], 'saturation_warn')

    def test_last_command_is_zero_after_sigint(self):
        self.check_last_command_is_zero(signal.SIGINT, '/shutdown_sigint')

    def test_last_command_is_zero_after_sigterm(self):
        self.check_last_command_is_zero(signal.SIGTERM, '/shutdown_sigterm')

    def check_last_command_is_zero(self, signum, ns):
        """A running node, odometry at 10 Hz with the robot off the path:
        it drives, then the signal: the last cmd_vel is zero, exit code 0."""
        rospy.set_param(ns + '/robot_description', open(URDF).read())
        commands = []
        rospy.Subscriber(ns + '/cmd_vel', Twist, commands.append)
        odom_pub = rospy.Publisher(ns + '/odom', Odometry, queue_size=5)
        proc = subprocess.Popen([node_binary(), '__ns:=' + ns, '__name:=nasmc_node'],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        try:
            deadline = time.time() + 15.0
            while time.time() < deadline and not any(c.linear.x != 0 for c in commands):
                msg = Odometry()
                msg.header.stamp = rospy.Time.now()
                msg.header.frame_id = 'odom'
                msg.pose.pose.position.x = -0.5
                msg.pose.pose.orientation.w = 1.0
                odom_pub.publish(msg)
                time.sleep(0.1)
            self.assertTrue(any(c.linear.x != 0 for c in commands),
                            'the node never drove')
            proc.send_signal(signum)
            code = proc.wait(timeout=15.0)
        finally:
            if proc.poll() is None:
                proc.kill()
        time.sleep(0.5)
        output = proc.stdout.read().decode(errors='replace')
        self.assertEqual(0, code, output)
        last = commands[-1]
        self.assertEqual((0.0, 0.0), (last.linear.x, last.angular.z),
                         'last command was not zero')

    def start_running_node(self, ns, extra_params=None):
        """nasmc_node in ns, fed odometry that keeps it driving."""
        rospy.set_param(ns + '/robot_description', open(URDF).read())
        for key, value in (extra_params or {}).items():
            rospy.set_param(ns + '/nasmc_node/' + key, value)
        commands = []
        rospy.Subscriber(ns + '/cmd_vel', Twist, commands.append)
        odom_pub = rospy.Publisher(ns + '/odom', Odometry, queue_size=5)
        proc = subprocess.Popen([node_binary(), '__ns:=' + ns, '__name:=nasmc_node'],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        timer = rospy.Timer(rospy.Duration(0.1), lambda _: odom_pub.publish(
            self.odometry_at(-0.5)))
        return proc, commands, timer

    @staticmethod
    def odometry_at(x):
        msg = Odometry()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = 'odom'
        msg.pose.pose.position.x = x
        msg.pose.pose.orientation.w = 1.0
        return msg

    @staticmethod
    def stop(proc, timer):
        timer.shutdown()
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                return proc.wait(timeout=15.0)
            except subprocess.TimeoutExpired:
                proc.kill()
        return proc.returncode

    def test_reconfigure_refuses_invalid_gains(self):
        ns = '/reconfigure'
        proc, _, timer = self.start_running_node(ns)
        try:
            client = dynamic_reconfigure.client.Client(ns + '/nasmc_node', timeout=15)
            before = client.get_configuration(timeout=5)
            # alpha T0 must stay <= 1: 20 1/s at T0 = 0.1 s is refused.
            after = client.update_configuration({'alpha_linear': 20.0})
            self.assertEqual(before['alpha_linear'], after['alpha_linear'])
            after = client.update_configuration({'gamma_f': 0.3})
            self.assertAlmostEqual(0.3, after['gamma_f'])
            self.assertIsNone(proc.poll(), 'node died on a reconfigure request')
        finally:
            self.assertEqual(0, self.stop(proc, timer))
        output = proc.stdout.read().decode(errors='replace')
        self.assertIn('dynamic_reconfigure change refused', output)
        self.assertIn('alpha', output)

    def test_stop_start_and_weights_round_trip(self):
        ns = '/services'
        weights = os.path.join(tempfile.mkdtemp(), 'weights.txt')
        proc, commands, timer = self.start_running_node(ns, {'weights_file': weights})
        try:
            srv = lambda name: rospy.ServiceProxy(ns + '/nasmc_node/' + name, Trigger)
            rospy.wait_for_service(ns + '/nasmc_node/stop', timeout=15)
            deadline = time.time() + 10
            while time.time() < deadline and not any(c.linear.x != 0 for c in commands):
                time.sleep(0.05)
            self.assertTrue(srv('stop')().success)
            time.sleep(0.3)
            del commands[:]
            time.sleep(0.5)
            self.assertTrue(commands, 'no commands while stopped')
            self.assertTrue(all(c.linear.x == 0 and c.angular.z == 0 for c in commands),
                            'moving while stopped')
            self.assertTrue(srv('start')().success)
            time.sleep(0.5)
            self.assertTrue(any(c.linear.x != 0 for c in commands), 'did not restart')
            result = srv('save_weights')()
            self.assertTrue(result.success, result.message)
            self.assertTrue(srv('reset')().success)
        finally:
            self.assertEqual(0, self.stop(proc, timer))
        with open(weights) as f:
            self.assertTrue(f.read().startswith('nasmc-weights 1'))

        # The saved file is accepted as initial weights by a new node.
        proc, _, timer = self.start_running_node(
            '/services2', {'initial_weights_file': weights})
        try:
            time.sleep(3.0)
            self.assertIsNone(proc.poll(), 'node with saved weights did not start')
        finally:
            self.stop(proc, timer)
        output = proc.stdout.read().decode(errors='replace')
        self.assertIn('initial weights loaded', output)

    def test_reference_path_topic(self):
        """A stamped nav_msgs/Path replaces the generator (and is drawn on
        ~reference_path); one with stamps that do not increase is refused."""
        ns = '/path_topic'
        drawn = []
        rospy.Subscriber(ns + '/nasmc_node/reference_path', Path, drawn.append)
        proc, _, timer = self.start_running_node(ns)
        path_pub = rospy.Publisher(ns + '/reference_trajectory', Path,
                                   queue_size=1, latch=True)
        try:
            # the node's start-up, on a machine busy with other work, is
            # not what this test is about: 30 s
            deadline = time.time() + 30
            while time.time() < deadline and not drawn:
                time.sleep(0.05)
            self.assertTrue(drawn, 'no ~reference_path within 30 s of start-up')

            def path(stamps):
                msg = Path()
                msg.header.frame_id = 'odom'
                for i, stamp in enumerate(stamps):
                    pose = PoseStamped()
                    pose.header.stamp = rospy.Time(stamp)
                    pose.pose.position.x = 0.5 * i
                    pose.pose.orientation.w = 1.0
                    msg.poses.append(pose)
                return msg

            path_pub.publish(path([10.0, 12.0, 14.0]))
            deadline = time.time() + 10
            while time.time() < deadline and not (
                    len(drawn) >= 2 and drawn[-1].poses and
                    abs(drawn[-1].poses[-1].pose.position.x - 1.0) < 1e-9):
                time.sleep(0.05)
            self.assertGreaterEqual(len(drawn), 2, 'path not taken up')
            self.assertAlmostEqual(1.0, drawn[-1].poses[-1].pose.position.x)
            path_pub.publish(path([10.0, 10.0]))
            time.sleep(1.0)
        finally:
            self.assertEqual(0, self.stop(proc, timer))
        output = proc.stdout.read().decode(errors='replace')
        self.assertIn('following a 3-pose reference path over 4.00 s', output)
        self.assertIn('reference_trajectory refused', output)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'node_lifecycle', NodeLifecycle)
