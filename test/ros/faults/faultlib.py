"""Shared pieces of the fault rostests (test/ros/faults/*.test).

Each test starts the nodes under test itself (nasmc_node, pioneer_sim_node,
lcm-logger) as child processes, so that it can kill, restart or signal them
and read everything they printed. Parameters come from the .test file (the
controller's and the node's YAML loaded into the node's private namespace)
plus whatever the test sets before a start.
"""
import math
import os
import signal
import struct
import subprocess
import tempfile
import threading
import time

import roslib.packages
import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

PKG = 'nasmc'
PKG_DIR = roslib.packages.get_pkg_dir(PKG)

# Limits and sample time of config/nasmc.yaml; the tests read them back
# from the parameter server when they can.
T0 = 0.1


def binary(name):
    found = roslib.packages.find_node(PKG, name)
    if not found:
        raise RuntimeError('%s is not built' % name)
    return found[0]


def wait_for(condition, wall_seconds, step=0.005):
    """Polls condition() until it holds or wall_seconds pass."""
    deadline = time.time() + wall_seconds
    while time.time() < deadline and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(step)
    return condition()


class Process(object):
    """A child process whose stdout and stderr go to one temporary file."""

    def __init__(self, args, name):
        self.name = name
        self.log = tempfile.NamedTemporaryFile(
            'w+b', prefix='nasmc-fault-%s-' % name, suffix='.log', delete=False)
        self.proc = subprocess.Popen(args, stdout=self.log,
                                     stderr=subprocess.STDOUT)

    def alive(self):
        return self.proc.poll() is None

    def send(self, signum):
        if self.alive():
            self.proc.send_signal(signum)

    def wait(self, timeout=15.0):
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None

    def stop(self, signum=signal.SIGINT, timeout=15.0):
        """Signals the process and waits; its exit code (None if killed)."""
        if not self.alive():
            return self.proc.returncode
        self.send(signum)
        return self.wait(timeout)

    def text(self):
        self.log.flush()
        with open(self.log.name, 'rb') as f:
            return f.read().decode(errors='replace')


def start_controller(name='nasmc_node', ns='/', remaps=None, params=None):
    """nasmc_node as a child. params: private parameters set first."""
    prefix = ns.rstrip('/') + '/' + name
    for key, value in (params or {}).items():
        rospy.set_param(prefix + '/' + key, value)
    args = [binary('nasmc_node'), '__name:=' + name]
    if ns != '/':
        args.append('__ns:=' + ns)
    for src, dst in (remaps or {}).items():
        args.append('%s:=%s' % (src, dst))
    return Process(args, name)


def slowdown():
    """NASMC_TEST_SLOWDOWN (default 1): how many times slower the simulated
    robots of the rostests run than the tests ask, for nodes that are slower
    themselves (scripts/sanitize sets it for the sanitized nodes)."""
    return float(os.environ.get('NASMC_TEST_SLOWDOWN', '1'))


def start_simulator(name='RosAria', params=None, ns='/'):
    prefix = ns.rstrip('/') + '/' + name
    params = dict(params or {})
    if 'real_time_factor' in params:
        params['real_time_factor'] = params['real_time_factor'] / slowdown()
    for key, value in params.items():
        rospy.set_param(prefix + '/' + key, value)
    args = [binary('pioneer_sim_node'), '__name:=' + name]
    if ns != '/':
        args.append('__ns:=' + ns)
    return Process(args, name)


class ClockDriver(object):
    """Publishes /clock from a thread, real_time_factor times faster than
    real time in steps of `step` seconds. jump_to() moves it anywhere."""

    def __init__(self, start=1.0, step=0.01, real_time_factor=5.0):
        self.pub = rospy.Publisher('/clock', Clock, queue_size=10)
        self.now = start
        self.step = step
        self.rate = real_time_factor
        self.lock = threading.Lock()
        self.running = True
        self.paused = False
        self.thread = threading.Thread(target=self.run)
        self.thread.daemon = True
        self.thread.start()

    def run(self):
        wall_step = self.step / self.rate
        next_wall = time.time()
        while self.running and not rospy.is_shutdown():
            with self.lock:
                if not self.paused:
                    self.now += self.step
                stamp = rospy.Time.from_sec(round(self.now, 6))
            self.pub.publish(Clock(clock=stamp))
            next_wall += wall_step
            left = next_wall - time.time()
            if left > 0:
                time.sleep(left)
            else:
                next_wall = time.time()

    def time(self):
        with self.lock:
            return self.now

    def jump_to(self, t):
        with self.lock:
            self.now = t

    def wait_until(self, t, wall_seconds=60.0):
        return wait_for(lambda: self.time() >= t, wall_seconds)

    def close(self):
        self.running = False
        self.thread.join(2.0)


class Recorder(object):
    """Every cmd_vel and ~state seen, with the ROS time of receipt."""

    def __init__(self, cmd_topic, state_topic=None, odom_topic=None):
        from nasmc.msg import ControllerState
        self.lock = threading.Lock()
        self.commands = []  # (ros time, v, w)
        self.states = []
        self.odometry = []  # (ros time, msg)
        self.subs = [rospy.Subscriber(cmd_topic, Twist, self.on_cmd,
                                      queue_size=1000, tcp_nodelay=True)]
        if state_topic:
            self.subs.append(rospy.Subscriber(state_topic, ControllerState,
                                              self.on_state, queue_size=1000))
        if odom_topic:
            self.subs.append(rospy.Subscriber(odom_topic, Odometry,
                                              self.on_odom, queue_size=1000))

    def on_cmd(self, msg):
        with self.lock:
            self.commands.append((rospy.Time.now().to_sec(), msg.linear.x,
                                  msg.angular.z))

    def on_state(self, msg):
        with self.lock:
            self.states.append(msg)

    def on_odom(self, msg):
        with self.lock:
            self.odometry.append((rospy.Time.now().to_sec(), msg))

    def snapshot(self):
        with self.lock:
            return list(self.commands), list(self.states), list(self.odometry)

    def close(self):
        for s in self.subs:
            s.unregister()


def yaw_of(odometry_msg):
    """Heading [rad] of a nav_msgs/Odometry pose."""
    q = odometry_msg.pose.pose.orientation
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def limits():
    speed = rospy.get_param('/nasmc_node/limits/max_speed', [0.75, 1.745])
    accel = rospy.get_param('/nasmc_node/limits/max_accel', [1.0, 5.0])
    t0 = rospy.get_param('/nasmc_node/sample_time', T0)
    return [float(x) for x in speed], [float(x) for x in accel], float(t0)


def command_violations(commands, max_speed, max_accel, t0, eps=1e-9):
    """Problems in a cmd_vel sequence: non-finite values, speeds beyond the
    limits, and steps towards a non-zero command larger than max_accel T0
    (a step to zero is the safety stop, allowed at once)."""
    problems = []
    prev = (0.0, 0.0)
    for t, v, w in commands:
        cur = (v, w)
        for i in range(2):
            if not math.isfinite(cur[i]):
                problems.append('t=%.2f: non-finite command %r' % (t, cur))
            elif abs(cur[i]) > max_speed[i] + eps:
                problems.append('t=%.2f: channel %d at %.4f beyond %.4f'
                                % (t, i, cur[i], max_speed[i]))
        if cur != (0.0, 0.0):
            for i in range(2):
                step = abs(cur[i] - prev[i])
                if step > max_accel[i] * t0 + eps:
                    problems.append('t=%.2f: channel %d jumped %.4f -> %.4f '
                                    '(limit %.4f per sample)'
                                    % (t, i, prev[i], cur[i], max_accel[i] * t0))
        prev = cur
    return problems


def rms_error(states, t_from, t_to, by='trajectory'):
    """RMS and max of position_error over running states whose trajectory
    time (or header stamp, by='stamp') lies in [t_from, t_to]."""
    values = []
    for s in states:
        if s.mode != s.MODE_RUNNING:
            continue
        t = s.trajectory_time if by == 'trajectory' else s.header.stamp.to_sec()
        if t_from <= t <= t_to:
            values.append(s.position_error)
    if not values:
        return float('inf'), float('inf'), 0
    return (math.sqrt(sum(v * v for v in values) / len(values)), max(values),
            len(values))


# LCM event log (lcm-logger): per event, big-endian
# uint32 sync 0xEDA1DA01, int64 event number, int64 utime,
# int32 channel length, int32 data length, channel, data.
LOG_SYNC = 0xEDA1DA01
LOG_HEADER = struct.Struct('>IqqII')


def read_event_log(path):
    """(events, tail): events = [(number, utime, channel, data)] of every
    complete event; tail = bytes of a torn last event (0 if none). Raises
    ValueError on a bad sync word anywhere before the end."""
    with open(path, 'rb') as f:
        blob = f.read()
    events, pos = [], 0
    while pos < len(blob):
        if len(blob) - pos < LOG_HEADER.size:
            return events, len(blob) - pos
        sync, number, utime, clen, dlen = LOG_HEADER.unpack_from(blob, pos)
        if sync != LOG_SYNC:
            raise ValueError('bad sync 0x%08x at byte %d' % (sync, pos))
        end = pos + LOG_HEADER.size + clen + dlen
        if end > len(blob):
            return events, len(blob) - pos
        channel = blob[pos + LOG_HEADER.size:pos + LOG_HEADER.size + clen]
        data = blob[pos + LOG_HEADER.size + clen:end]
        events.append((number, utime, channel.decode('utf-8', 'replace'), data))
        pos = end
    return events, 0


def telemetry_type():
    """The lcm-gen Python class of nasmc.telemetry_t, as nasmc-plot finds
    or generates it."""
    import importlib.machinery
    import importlib.util
    path = os.path.join(PKG_DIR, 'scripts', 'nasmc-plot')
    loader = importlib.machinery.SourceFileLoader('nasmc_plot_module', path)
    spec = importlib.util.spec_from_loader('nasmc_plot_module', loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module.load_telemetry_type()
