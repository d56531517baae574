#!/usr/bin/python3
"""nasmc_node reads the driver's acceleration limits (driver_limits.test).

The simulated RosAria's firmware runs at 0.3 m/s^2 and 1.745 rad/s^2; the
node's own limits are 1.0 / 5.0. Checked:
  - ~limits (latched) applies 0.3 / 1.745 and names
    /RosAria/parameter_descriptions as their source, and ~state's max_accel
    and accel_limit never exceed them while running;
  - the pentagon is tracked: RMS position error between ~settle_time and
    ~end_time (reference time) below ~rms_bound, printed;
  - trans_accel and trans_decel 0.5 set through /RosAria/set_parameters
    reach ~limits (source /RosAria/parameter_updates) and ~state. (Both:
    the core has one rate per channel, bounded by acceleration and
    deceleration alike, so trans_accel alone would leave 0.3 from
    trans_decel.)
"""
import math
import os
import sys
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from nasmc.msg import ControllerState, DriveLimits

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'faults'))
from faultlib import wait_for  # noqa: E402

PKG = 'nasmc'
EPS = 1e-9
FIRMWARE = (0.3, 1.745)
CHANGED_TRANS_ACCEL = 0.5


class Recorder(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.states = []
        self.limits = []
        rospy.Subscriber('/nasmc_node/state', ControllerState, self.on_state,
                         queue_size=1000)
        rospy.Subscriber('/nasmc_node/limits', DriveLimits, self.on_limits,
                         queue_size=100)

    def on_state(self, msg):
        with self.lock:
            self.states.append(msg)

    def on_limits(self, msg):
        with self.lock:
            self.limits.append(msg)

    def snapshot(self):
        with self.lock:
            return list(self.states), list(self.limits)


def running(states):
    return [s for s in states if s.mode == ControllerState.MODE_RUNNING]


class DriverLimitsTest(unittest.TestCase):
    def test_limits_from_the_driver(self):
        settle = rospy.get_param('~settle_time', 50.0)
        end = rospy.get_param('~end_time', 150.0)
        bound = rospy.get_param('~rms_bound', 0.05)
        t0 = rospy.get_param('/nasmc_node/sample_time', 0.1)
        rec = Recorder()

        def applied(limits, accel):
            return (limits and limits[-1].driver_heard and
                    all(abs(limits[-1].max_accel[i] - accel[i]) < EPS
                        for i in range(2)))

        self.assertTrue(wait_for(lambda: applied(rec.snapshot()[1], FIRMWARE), 60),
                        'the firmware limits never reached ~limits: %r'
                        % (rec.snapshot()[1][-1:],))
        first = rec.snapshot()[1][-1]
        for i, name in enumerate(('trans_accel', 'rot_accel')):
            self.assertEqual('/RosAria/parameter_descriptions dflt ' + name,
                             first.max_accel_source[i])
        self.assertEqual((1.0, 5.0), tuple(first.own_max_accel))
        self.assertEqual('/RosAria', first.driver_namespace)

        self.assertTrue(wait_for(
            lambda: any(s.trajectory_time >= end for s in rec.snapshot()[0]), 120),
            'reference time never reached %g s' % end)
        states = running(rec.snapshot()[0])
        # Applied from the first step on or shortly after (asynchronous read):
        # from the first step that shows it, it must hold.
        since = [k for k, s in enumerate(states)
                 if abs(s.max_accel[0] - FIRMWARE[0]) < EPS]
        self.assertTrue(since, 'no ~state with max_accel %g' % FIRMWARE[0])
        under = states[since[0]:]
        over = [(s.trajectory_time, list(s.max_accel), list(s.accel_limit))
                for s in under
                if any(s.max_accel[i] > FIRMWARE[i] + EPS or
                       s.accel_limit[i] > FIRMWARE[i] + EPS for i in range(2))]
        self.assertEqual([], over[:5])
        # Steps of the command beyond accel_limit T0 from the previous one:
        # reported, not asserted. The core rate-limits from the command it
        # models the firmware applying, which after a delay or a stop is not
        # the previous command; the firmware itself enforces its own rate.
        fast_steps = 0
        for prev, cur in zip(under, under[1:]):
            if cur.step == prev.step + 1 and any(
                    abs(cur.u[i] - prev.u[i]) >
                    max(prev.accel_limit[i], cur.accel_limit[i]) * t0 + 1e-9
                    for i in range(2)):
                fast_steps += 1

        window = [s.position_error for s in under if settle <= s.trajectory_time <= end]
        self.assertGreater(len(window), 0.9 * (end - settle) / t0)
        rms = math.sqrt(sum(e * e for e in window) / len(window))
        worst = max(window)
        lags = [s.reference_lag for s in under]
        print('driver limits %s: RMS position error %.4f m (max %.4f m) over '
              '%d steps between %g s and %g s; reference lag max %.3f s; '
              'accel_limit min [%.3f, %.3f]; %d command steps beyond '
              'accel_limit T0'
              % (list(FIRMWARE), rms, worst, len(window), settle, end,
                 max(lags), min(s.accel_limit[0] for s in under),
                 min(s.accel_limit[1] for s in under), fast_steps))
        sys.stdout.flush()
        self.assertLess(rms, bound, 'max error %.4f m' % worst)

        # A change through the driver's dynamic_reconfigure server.
        client = dynamic_reconfigure.client.Client('/RosAria', timeout=15)
        client.update_configuration({'trans_accel': CHANGED_TRANS_ACCEL,
                                     'trans_decel': CHANGED_TRANS_ACCEL})
        wanted = (CHANGED_TRANS_ACCEL, FIRMWARE[1])
        self.assertTrue(wait_for(lambda: applied(rec.snapshot()[1], wanted), 30),
                        'trans_accel %g never reached ~limits: %r'
                        % (CHANGED_TRANS_ACCEL, rec.snapshot()[1][-1:]))
        self.assertEqual('/RosAria/parameter_updates trans_accel',
                         rec.snapshot()[1][-1].max_accel_source[0])
        self.assertTrue(wait_for(lambda: any(
            abs(s.max_accel[0] - CHANGED_TRANS_ACCEL) < EPS
            for s in running(rec.snapshot()[0])), 30),
            '~state never showed max_accel %g' % CHANGED_TRANS_ACCEL)
        later = [s for s in running(rec.snapshot()[0])
                 if abs(s.max_accel[0] - CHANGED_TRANS_ACCEL) < EPS]
        self.assertTrue(all(s.accel_limit[0] <= CHANGED_TRANS_ACCEL + EPS
                            for s in later))
        print('after trans_accel, trans_decel %g: ~state max_accel %r, accel_limit %r'
              % (CHANGED_TRANS_ACCEL, list(later[-1].max_accel),
                 list(later[-1].accel_limit)))


if __name__ == '__main__':
    rospy.init_node('driver_limits_test')
    rostest.rosrun(PKG, 'driver_limits', DriverLimitsTest, sys.argv)
