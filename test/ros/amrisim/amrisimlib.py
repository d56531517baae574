"""Shared pieces of the rostests against the real driver stack
(test/ros/amrisim/*.test): AMRISim, the emulated Pioneer firmware, through
scripts/nasmc-amrisim, and RosAria, both as child processes of the test so
that it can kill and restart them. Built by scripts/install-pioneer-stack.

Each test file uses its own AMRISim port (and rostest gives it its own ROS
master port), so the tests run one after another without leftovers; the
driver test, which starts AMRISim itself, takes the first free port from its
own."""
import os
import signal
import socket
import sys

import roslib.packages
import rospy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'faults'))
import faultlib  # noqa: E402,F401  (re-exported for the tests)

PKG_DIR = faultlib.PKG_DIR


def rosaria_binary():
    try:
        found = roslib.packages.find_node('rosaria', 'RosAria')
    except Exception:  # rospkg raises when the package is unknown
        found = None
    if not found:
        raise RuntimeError(
            'RosAria is not on the ROS package path: run scripts/install-pioneer-stack, '
            'then build nasmc again (its workspace overlays RosAria\'s)')
    return found[0]


def port_open(port):
    try:
        with socket.create_connection(('127.0.0.1', port), timeout=0.2):
            return True
    except OSError:
        return False


def free_port(first, tries=50):
    """The first port from first on that nothing listens on and that can be
    bound: another AMRISim on the machine (a second test run, a bench) then
    does not fail this one."""
    for port in range(first, first + tries):
        if port_open(port):
            continue
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            try:
                s.bind(('', port))
            except OSError:
                continue
        return port
    raise RuntimeError('no free port in %d-%d for AMRISim' % (first, first + tries - 1))


def start_amrisim(port, model='p3dx'):
    """AMRISim on port, waited for until it accepts connections."""
    if port_open(port):
        raise RuntimeError('port %d is taken before the test: a leftover AMRISim?' % port)
    proc = faultlib.Process(
        [os.path.join(PKG_DIR, 'scripts', 'nasmc-amrisim'), '--model', model,
         '--port', str(port), '--odometry-error', 'none'], 'amrisim-%d' % port)
    if not faultlib.wait_for(lambda: 'ready on port' in proc.text() or not proc.alive(), 30):
        raise RuntimeError('AMRISim did not start:\n' + proc.text()[-3000:])
    if not proc.alive():
        raise RuntimeError('AMRISim exited:\n' + proc.text()[-3000:])
    return proc


def start_rosaria(port, name='RosAria'):
    """RosAria connected to the emulated firmware on port."""
    return faultlib.Process([rosaria_binary(), '__name:=' + name,
                             '_port:=localhost:%d' % port], 'rosaria-%d' % port)


def speed_of(odometry_msg):
    return odometry_msg.twist.twist.linear.x, odometry_msg.twist.twist.angular.z


def share_within(states, t_from, t_to, bound=0.02):
    """Share of running steps in [t_from, t_to] (trajectory time) with the
    position error within bound."""
    values = [s.position_error for s in states if s.mode == s.MODE_RUNNING and
              t_from <= s.trajectory_time <= t_to]
    if not values:
        return 0.0
    return sum(1 for v in values if v <= bound) / float(len(values))


def stop_all(*processes):
    """Stops in order; AMRISim's wrapper kills AMRISim on SIGINT."""
    for p in processes:
        if p is not None:
            p.stop(signal.SIGINT, timeout=10.0)


def wait_for_message(topic, msg_type, wall_seconds):
    try:
        return rospy.wait_for_message(topic, msg_type, timeout=wall_seconds)
    except rospy.ROSException:
        return None
