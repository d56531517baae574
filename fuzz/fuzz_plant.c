/* libFuzzer harness: nasmc_plant_init with arbitrary plant settings, then
 * nasmc_plant_step / nasmc_plant_measure with arbitrary commands. Refused
 * settings must be refused with a message; with accepted ones the applied
 * command stays within the firmware clamps (a NaN or inf command counts as
 * 0), and the plant never reads outside its delay queue. The plant's own
 * speeds may grow without bound when the Euler model (2) is unstable at a
 * long T0: that is the model, not a fault, so speeds are not checked.
 *
 * Input layout: up to 15 setting edits (field byte, value), then per step
 * a command pair until the data runs out. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_common.h"

static void edit(nasmc_plant_settings *s, fz_reader *r)
{
    const uint8_t f = fz_u8(r);
    const unsigned n_lc = NASMC_PLANT_MAX_LOAD_CHANGES;
    switch (f % 26u) {
    case 0:
    case 1:
    case 2:
    case 3:
    case 4:
    case 5: s->theta.theta[f % 26u] = fz_double(r); return;
    case 6: s->t0 = fz_double(r); return;
    case 7: s->a = fz_double(r); return;
    case 8:
    case 9:
    case 10: s->initial_pose[f % 26u - 8] = fz_double(r); return;
    case 11:
    case 12: s->max_speed[f % 26u - 11] = fz_double(r); return;
    case 13:
    case 14: s->max_accel[f % 26u - 13] = fz_double(r); return;
    case 15: s->delay_steps = (int8_t)fz_u8(r); return;
    case 16: s->slip_std = fz_double(r); return;
    case 17:
    case 18: s->speed_noise_std[f % 26u - 17] = fz_double(r); return;
    case 19:
    case 20: s->speed_bias[f % 26u - 19] = fz_double(r); return;
    case 21:
    case 22:
    case 23: s->odometry_noise_std[f % 26u - 21] = fz_double(r); return;
    case 24: s->load_change_count = (int8_t)fz_u8(r); return;
    default: {
        const uint8_t which = fz_u8(r);
        nasmc_load_change *lc = &s->load_changes[which % n_lc];
        if (which & 0x80u)
            lc->time = fz_double(r);
        else
            lc->theta_scale[(which >> 4) % 6] = fz_double(r);
        return;
    }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    nasmc_plant_settings s;
    nasmc_plant p;
    nasmc_odometry odom;
    char message[160];
    int edits, i, steps = 0;

    nasmc_plant_settings_default(&s);
    for (i = 0; i < NASMC_PLANT_MAX_LOAD_CHANGES; ++i) {
        int j;
        s.load_changes[i].time = 1.0 * i;
        for (j = 0; j < 6; ++j) s.load_changes[i].theta_scale[j] = 1.0;
    }
    edits = fz_u8(&r) % 16;
    for (i = 0; i < edits; ++i) edit(&s, &r);
    message[0] = '\0';
    if (nasmc_plant_init(&p, &s, message, sizeof(message)) != 0) {
        FZ_CHECK(message[0] != '\0', "plant refused without a message");
        return 0;
    }
    while (fz_more(&r) && steps < 4096) {
        double cmd[2], prev[2];
        cmd[0] = fz_double(&r);
        cmd[1] = fz_double(&r);
        prev[0] = p.applied[0];
        prev[1] = p.applied[1];
        nasmc_plant_step(&p, cmd);
        nasmc_plant_measure(&p, &odom);
        for (i = 0; i < 2; ++i) {
            const double step = s.max_accel[i] * s.t0;
            FZ_CHECK(isfinite(p.applied[i]) && fabs(p.applied[i]) <= s.max_speed[i],
                     "applied[%d] = %g beyond max_speed %g", i, p.applied[i], s.max_speed[i]);
            FZ_CHECK(fabs(p.applied[i] - prev[i]) <= step * (1.0 + 1e-12),
                     "applied[%d] jumped by %g > max_accel*T0 = %g", i,
                     fabs(p.applied[i] - prev[i]), step);
        }
        FZ_CHECK(p.queue_head >= 0 && p.queue_head <= s.delay_steps,
                 "queue head %d outside the delay line", p.queue_head);
        ++steps;
    }
    return 0;
}
