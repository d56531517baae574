/* Swing guard: a pose loop (3) faster than the robot can follow, behind a
 * firmware limit below the one in effect or a delay longer than the
 * estimate, swings x_ref from one speed limit to the other; the
 * kinematic gains are then backed off (doc/design.md, "Swing guard"). */
#include <math.h>

#include "internal.h"

/* x_ref visits a limit when it is beyond this share of max_speed. */
#define SWING_SHARE 0.9
/* Reversals in a row that make a swing; all but the first must count
 * (within NASMC_SWING_WINDOW of x_ref's last sample at the other limit,
 * and SWING_SUSTAINED). */
#define SWING_REVERSALS 2
/* A reversal counts only if the position error then is at least this
 * share of the one at the reversal before: a transient that converges
 * (the approach to the path at the start) swings with a shrinking error. */
#define SWING_SUSTAINED 0.9

void nasmc_swing_guard_reset(nasmc_controller *c)
{
    nasmc_state *st = &c->state;
    int i;
    st->kinematic_scale = 1.0;
    for (i = 0; i < 2; ++i) {
        st->swing_sign[i] = 0;
        st->swing_age[i] = 0;
        st->swing_count[i] = 0;
        st->swing_error[i] = 0.0;
    }
}

void nasmc_swing_guard_observe(nasmc_controller *c, const double x_ref[2],
                               const double pose_error[2])
{
    const nasmc_settings *s = &c->settings;
    nasmc_state *st = &c->state;
    const double error = hypot(pose_error[0], pose_error[1]);
    const int window = c->cache.swing_window;
    int i;
    if (!(s->kinematic_swing_backoff < 1.0)) return;
    if (st->steps < (uint64_t)c->cache.swing_warmup) return;
    for (i = 0; i < 2; ++i) {
        const double edge = SWING_SHARE * s->max_speed[i];
        const int side = x_ref[i] >= edge ? 1 : x_ref[i] <= -edge ? -1 : 0;
        if (st->swing_age[i] <= window) st->swing_age[i]++;
        if (!side) continue;
        if (side == -st->swing_sign[i]) {
            const int counts =
                st->swing_age[i] <= window && error >= SWING_SUSTAINED * st->swing_error[i];
            st->swing_count[i] = counts ? st->swing_count[i] + 1 : 1;
            st->swing_error[i] = error;
            if (st->swing_count[i] >= SWING_REVERSALS) {
                const double scaled = st->kinematic_scale * s->kinematic_swing_backoff;
                st->kinematic_scale =
                    scaled > s->kinematic_swing_floor ? scaled : s->kinematic_swing_floor;
                st->swing_count[i] = 0;
            }
        }
        st->swing_sign[i] = side;
        st->swing_age[i] = 0;
    }
}
