/* The core's model of the Pioneer firmware between command and wheels:
 * the command delay, the acceleration limit in effect, and what the
 * measured speeds say about both (doc/design.md, "What the robot
 * applied"). */
#include <math.h>
#include <string.h>

#include "internal.h"

/* A lag run this long (0.8 s) lowers the limit; a first-order robot of
 * time constant theta1 catches up with a ramp within ~theta1 ln 3, which
 * is 0.6 s for the slowest identified Pioneer. */
#define DETECT_RUN 5
/* The robot lags when the model's applied command changes this many
 * times faster than the measured speed. */
#define DETECT_RATIO 1.6
/* The model ramps when its applied command moves at this share of the
 * limit over the window; the measured acceleration is flat when it grew
 * by less than this factor over the last two samples. */
#define DETECT_RAMP 0.5
#define DETECT_FLAT 1.15
/* The new limit: the fastest averaged acceleration seen, with a margin
 * (a sluggish robot, theta1 0.5 s, shows 0.8 of its firmware's ramp over
 * the window). */
#define DETECT_MARGIN 1.15
/* closing_at_a_ramp(): the steps of the two halves of the window agree
 * within DETECT_CLOSING_FLAT while step / gap changed by DETECT_CLOSING_GAP. */
#define DETECT_CLOSING_FLAT 0.2
#define DETECT_CLOSING_GAP 1.3
/* closing_at_a_ramp() holds only at the ends of a ramp, a sample or two
 * each: CLOSING_HITS of them within CLOSING_MEMORY samples of each other
 * lower the limit. */
#define CLOSING_HITS 2
#define CLOSING_MEMORY 20
/* Neighbouring candidate limits are this factor apart; the lowest
 * candidate, max_accel LIMIT_GRID_RATIO^(NASMC_LIMIT_CANDIDATES - 1) =
 * 0.185 max_accel, is also the lowest limit the detector may find. */
#define LIMIT_GRID_RATIO 0.7860030855966228 /* 0.3^(1/5) */
/* While a longer delay explains the robot better, a lag run does not take
 * the limit below this share of max_accel: the run's ramp then includes
 * the robot's dead time (seed 12 case 14 not told: 0.186 m/s^2 at 1.0 s
 * for a firmware of 0.308, then 106 mm against 8). */
#define LAG_RUN_FLOOR 0.3
/* Samples of pushing at the limit with the robot keeping up before the
 * limit in effect is raised by DETECT_RAISE. */
#define KEEPUP_RUN 5
#define KEEPUP_SHARE 0.9
#define DETECT_RAISE 1.1
/* Delay estimator: forgetting per sample, samples a new lag must win in
 * a row, and by how much its correlation must beat the current one. */
#define DELAY_FORGETTING 0.99
#define DELAY_CONFIRM 30
#define DELAY_MARGIN 1.5

/* Where the estimate starts: Pioneer commands typically take effect one
 * packet later, and predicting one sample too far costs less than one too
 * short. */
#define DELAY_INITIAL 1
/* The candidate limits are compared over the samples in which the
 * model's applied command ramps (only there does a limit shape the
 * speeds), with this forgetting per such sample, once their fits had
 * LOWER_WARMUP samples to settle: before that, on a steady circle, the
 * lowest candidate smoothed the command's noise and won. EVIDENCE_MIN
 * ramp samples must be in the memory, and a lower candidate must win
 * LOWER_CONFIRM of them in a row. */
#define EVIDENCE_FORGETTING 0.95
#define EVIDENCE_MIN 8.0
#define LOWER_WARMUP 100
#define LOWER_CONFIRM 10

/* The lowest limit the detector may find: detect_floor, or the lowest
 * candidate if higher, never above max_accel. */
static double detect_floor(const nasmc_controller *c, int i)
{
    const nasmc_settings *s = &c->settings;
    const double relative = c->state.fw.limit_grid[NASMC_LIMIT_CANDIDATES - 1][i];
    const double wanted = relative > s->detect_floor[i] ? relative : s->detect_floor[i];
    return wanted < s->max_accel[i] ? wanted : s->max_accel[i];
}

static void place_candidates(nasmc_controller *c);

static int delay_setting(const nasmc_settings *s)
{
    return s->delay_steps == NASMC_DELAY_AUTO ? DELAY_INITIAL : s->delay_steps;
}

void nasmc_firmware_reset(nasmc_controller *c)
{
    nasmc_firmware_state *fw = &c->state.fw;
    int i, j;
    memset(fw, 0, sizeof(*fw));
    fw->accel_limit[0] = c->settings.max_accel[0];
    fw->accel_limit[1] = c->settings.max_accel[1];
    fw->delay = delay_setting(&c->settings);
    /* nothing is learned before the limit detector can judge a sample */
    fw->quiet[0] = fw->quiet[1] = NASMC_DETECT_WINDOW + 1;
    for (j = 0; j <= NASMC_MAX_DELAY_STEPS; ++j)
        for (i = 0; i < 2; ++i) {
            fw->cand_gain[j][i] = 0.3;
            fw->cand_cov[j][i] = 1.0;
        }
    for (j = 0; j < NASMC_LIMIT_CANDIDATES; ++j)
        for (i = 0; i < 2; ++i) {
            int r;
            fw->limit_fit[j][i][0] = 0.3;
            fw->limit_fit[j][i][1] = -0.3;
            for (r = 0; r < 3; ++r) fw->limit_cov[j][i][r][r] = 1.0;
        }
    place_candidates(c);
}

void nasmc_firmware_limits_changed(nasmc_controller *c)
{
    nasmc_firmware_state *fw = &c->state.fw;
    int i, m;
    for (i = 0; i < 2; ++i) {
        fw->accel_limit[i] = c->settings.max_accel[i];
        fw->mismatch_run[i] = fw->keepup_run[i] = fw->closing_hits[i] = 0;
        fw->judged_run[i] = fw->limit_judged[i] = 0;
        fw->run_peak[i] = 0.0;
    }
    /* the ramps' evidence was of the old candidates */
    for (i = 0; i < 2; ++i) {
        fw->lower_run[i] = 0;
        fw->ramp_weight[i] = 0.0;
        for (m = 0; m < NASMC_LIMIT_CANDIDATES; ++m) fw->ramp_residual[m][i] = 0.0;
    }
    if (c->settings.delay_steps != NASMC_DELAY_AUTO) fw->delay = c->settings.delay_steps;
    place_candidates(c);
}

/* Candidate m's limit before the floor: max_accel LIMIT_GRID_RATIO^m. */
static void place_candidates(nasmc_controller *c)
{
    nasmc_firmware_state *fw = &c->state.fw;
    int i, m;
    for (i = 0; i < 2; ++i) {
        double grid = c->settings.max_accel[i];
        for (m = 0; m < NASMC_LIMIT_CANDIDATES; ++m, grid *= LIMIT_GRID_RATIO)
            fw->limit_grid[m][i] = grid;
    }
}

/* Candidate m's limit, floored like the detector. */
static double candidate_limit(const nasmc_controller *c, int i, int m)
{
    const double grid = c->state.fw.limit_grid[m][i];
    const double floor = detect_floor(c, i);
    return grid > floor ? grid : floor;
}

/* The candidate whose unfloored limit is nearest to limit, on a log
 * scale: past the geometric midpoint to the next, the next. */
static int nearest_candidate(const nasmc_firmware_state *fw, int i, double limit)
{
    int m = 0;
    while (m + 1 < NASMC_LIMIT_CANDIDATES &&
           limit * limit < fw->limit_grid[m][i] * fw->limit_grid[m + 1][i])
        ++m;
    return m;
}

/* The firmware's clamps at a rate limit: rate from the previous applied
 * command, then magnitude. */
static double apply_at(const nasmc_controller *c, int i, double u, double previous, double rate)
{
    const double step = rate * c->settings.t0;
    const double lim = c->settings.max_speed[i];
    return nasmc_clamp(nasmc_clamp(u, previous - step, previous + step), -lim, lim);
}

/* The firmware's clamps: rate from the previous applied command at the
 * limit in effect, then magnitude. *clamped is set when they changed u. */
static double firmware_apply(const nasmc_controller *c, int i, double u, double previous,
                             int *clamped)
{
    const double v = apply_at(c, i, u, previous, c->state.fw.accel_limit[i]);
    if (clamped) *clamped = fabs(v - u) > 1e-12;
    return v;
}

int nasmc_firmware_in_flight(const nasmc_controller *c, double v[NASMC_MAX_DELAY_STEPS][2])
{
    const nasmc_firmware_state *fw = &c->state.fw;
    const int d = fw->delay;
    int i, j;
    for (i = 0; i < 2; ++i) {
        double prev = fw->applied[i];
        for (j = 0; j < d; ++j) {
            /* v(k+j) applies u(k+j-d) = sent[d-1-j] */
            prev = firmware_apply(c, i, fw->sent[d - 1 - j][i], prev, NULL);
            v[j][i] = prev;
        }
    }
    return d;
}

void nasmc_firmware_commit(nasmc_controller *c, const double u[2])
{
    nasmc_firmware_state *fw = &c->state.fw;
    const int d = fw->delay;
    int i, j;
    for (i = 0; i < 2; ++i) {
        int clamped;
        for (j = NASMC_MAX_DELAY_STEPS; j > 0; --j) fw->sent[j][i] = fw->sent[j - 1][i];
        fw->sent[0][i] = u[i];
        fw->applied[i] = firmware_apply(c, i, fw->sent[d][i], fw->applied[i], &clamped);
        /* what the firmware did to v(k) shows in x(k+1); the regressors
         * carry it one sample more */
        if (clamped && fw->quiet[i] < 2) fw->quiet[i] = 2;
        for (j = 0; j <= NASMC_MAX_DELAY_STEPS; ++j)
            fw->cand_applied[j][i] =
                firmware_apply(c, i, fw->sent[j][i], fw->cand_applied[j][i], NULL);
        /* the candidate limits serve only the detector */
        if (c->settings.detect_limits)
            for (j = 0; j < NASMC_LIMIT_CANDIDATES; ++j)
                fw->limit_applied[j][i] = apply_at(c, i, fw->sent[d][i], fw->limit_applied[j][i],
                                                   candidate_limit(c, i, j));
    }
}

void nasmc_firmware_stopped(nasmc_controller *c)
{
    nasmc_firmware_state *fw = &c->state.fw;
    int i;
    memset(fw->sent, 0, sizeof(fw->sent));
    fw->resync = 1;
    for (i = 0; i < 2; ++i) {
        fw->quiet[i] = NASMC_MAX_DELAY_STEPS + NASMC_DETECT_WINDOW + 2;
        fw->mismatch_run[i] = fw->keepup_run[i] = fw->closing_hits[i] = 0;
    }
}

int nasmc_firmware_lagging(const nasmc_controller *c, int channel)
{
    return c->state.fw.lagging_now[channel];
}

int nasmc_firmware_limit_judged(const nasmc_controller *c, int channel)
{
    return c->state.fw.limit_judged[channel];
}

static void push_history(nasmc_firmware_state *fw, const double x[2])
{
    int j, i;
    for (i = 0; i < 2; ++i)
        fw->x_hist[NASMC_DETECT_WINDOW + 1][i] = fw->x_hist[NASMC_DETECT_WINDOW][i];
    for (j = NASMC_DETECT_WINDOW; j > 0; --j)
        for (i = 0; i < 2; ++i) {
            fw->x_hist[j][i] = fw->x_hist[j - 1][i];
            fw->v_hist[j][i] = fw->v_hist[j - 1][i];
        }
    for (i = 0; i < 2; ++i) {
        fw->x_hist[0][i] = x[i];
        fw->v_hist[0][i] = fw->applied[i];
    }
    if (fw->hist_count <= NASMC_DETECT_WINDOW) fw->hist_count++;
}

/* The second sign of a lower limit, for ramps too short for the first
 * (the model's command arrives within a sample or two while the robot
 * takes many): the robot closes the gap to the command by the same step
 * every sample, as a ramp does, while a first-order robot closes the same
 * share of it. Compares the two halves of the window. */
static int closing_at_a_ramp(const nasmc_controller *c, int i, double *rate)
{
    const nasmc_settings *s = &c->settings;
    const nasmc_firmware_state *fw = &c->state.fw;
    const double step = fw->accel_limit[i] * s->t0;
    const double dx_late = 0.5 * (fw->x_hist[0][i] - fw->x_hist[2][i]);
    const double dx_early = 0.5 * (fw->x_hist[3][i] - fw->x_hist[5][i]);
    const double gap_late =
        0.5 * (fw->v_hist[0][i] - fw->x_hist[1][i] + fw->v_hist[1][i] - fw->x_hist[2][i]);
    const double gap_early =
        0.5 * (fw->v_hist[3][i] - fw->x_hist[4][i] + fw->v_hist[4][i] - fw->x_hist[5][i]);
    const double dx_low = fmin(fabs(dx_late), fabs(dx_early));
    const double dx_high = fmax(fabs(dx_late), fabs(dx_early));
    double r_late, r_early;
    /* moving towards the command in both halves, at least at the lowest
     * firmware ramp there is: a robot behind a ramp soon moves at its rate */
    if (!(dx_late * dx_early > 0.0 && dx_late * gap_late > 0.0 && dx_early * gap_early > 0.0))
        return 0;
    if (dx_low < 0.9 * detect_floor(c, i) * s->t0) return 0;
    if (dx_high - dx_low > DETECT_CLOSING_FLAT * dx_high) return 0;
    if (dx_high * DETECT_RATIO >= step) return 0;
    /* the gap moved by two of those steps at least between the halves
     * (3 samples apart): not a steady lag, nor the offset of theta4 != 1 */
    if (fabs(gap_late - gap_early) < 2.0 * dx_high) return 0;
    r_late = fabs(dx_late / gap_late);
    r_early = fabs(dx_early / gap_early);
    *rate = dx_high / s->t0;
    return fmax(r_late, r_early) >= DETECT_CLOSING_GAP * fmin(r_late, r_early);
}

/* No longer delay explains the robot better than the one in effect: with
 * the estimate short, the model's command leads the robot's and its gap
 * looks closed at a ramp. */
static int delay_not_short(const nasmc_controller *c)
{
    const nasmc_firmware_state *fw = &c->state.fw;
    int j;
    for (j = fw->delay + 1; j <= NASMC_MAX_DELAY_STEPS; ++j)
        if (fw->cand_residual[j] < fw->cand_residual[fw->delay]) return 0;
    return 1;
}

/* The robot showed a limit below the one in effect: observed, floored. */
static void lower_limit(nasmc_controller *c, int i, double observed)
{
    const nasmc_settings *s = &c->settings;
    nasmc_firmware_state *fw = &c->state.fw;
    const double floor = detect_floor(c, i);
    const double lowered = observed > floor ? observed : floor;
    const double step = lowered * s->t0;
    double restart = fw->v_hist[NASMC_DETECT_WINDOW][i];
    int j;
    if (!(lowered < fw->accel_limit[i])) return;
    /* a slow robot lags a ramp too: lower only if the lower limit
     * explains the speeds better than the one in effect */
    if (!(fw->limit_residual[nearest_candidate(fw, i, lowered)][i] * DELAY_MARGIN <
          fw->limit_residual[nearest_candidate(fw, i, fw->accel_limit[i])][i]))
        return;
    /* where the firmware's setpoint is if the new limit held over the
     * window: the measured speed on a robot that follows its firmware,
     * ahead of it on one that lags by its own inertia */
    for (j = NASMC_DETECT_WINDOW - 1; j >= 0; --j)
        restart = nasmc_clamp(fw->v_hist[j][i], restart - step, restart + step);
    fw->accel_limit[i] = lowered;
    fw->applied[i] = restart;
    for (j = 0; j <= NASMC_MAX_DELAY_STEPS; ++j) {
        fw->cand_applied[j][i] = restart;
        /* the delay candidates were judged under the old limit, where a
         * longer delay mimics a slower ramp */
        fw->cand_residual[j] = 0.0;
    }
    fw->candidate_count = 0;
    if (fw->quiet[i] < NASMC_DETECT_WINDOW + 1) fw->quiet[i] = NASMC_DETECT_WINDOW + 1;
    fw->mismatch_run[i] = 0;
    fw->closing_hits[i] = 0;
    fw->limit_judged[i] = 1;
}

/* Compares how fast the measured speed moves with how fast the model's
 * applied command moves, over NASMC_DETECT_WINDOW samples. A firmware
 * limit below the one in effect makes the robot ramp at its own limit
 * while the model ramps at ours: the gap grows and the measured
 * acceleration stays flat. Or closing_at_a_ramp(). */
static void detect_limits(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    nasmc_firmware_state *fw = &c->state.fw;
    const double window = NASMC_DETECT_WINDOW * s->t0;
    int i;
    if (fw->hist_count <= NASMC_DETECT_WINDOW) return;
    for (i = 0; i < 2; ++i) {
        const double limit = fw->accel_limit[i];
        const double a_meas = (fw->x_hist[0][i] - fw->x_hist[NASMC_DETECT_WINDOW][i]) / window;
        const double a_meas_before =
            (fw->x_hist[2][i] - fw->x_hist[NASMC_DETECT_WINDOW][i]) / (window - 2.0 * s->t0);
        const double a_cmd = (fw->v_hist[0][i] - fw->v_hist[NASMC_DETECT_WINDOW][i]) / window;
        /* the model ramps hard: a robot that follows it accelerates too */
        const int ramping = fabs(a_cmd) >= DETECT_RAMP * limit;
        /* a firmware ramp holds the acceleration flat; a first-order lag
         * lets it grow towards the command's */
        const int flat = fabs(a_meas) <= DETECT_FLAT * fabs(a_meas_before) + 0.05 * limit;
        /* linear only: a corner's angular ramp is short, and the robot's
         * own angular lag (theta2) shapes it as much as a limit would; on
         * pentagon_load_firmware the test lowered the loaded robot's
         * angular limit to the floor, 1.5 rad/s^2 against its 1.745 */
        double closing_rate = 0.0;
        const int closing = i == 0 && closing_at_a_ramp(c, i, &closing_rate);
        /* a closing sample counts in the run too, outside the delay guard:
         * counting it only in its own hits lost on the sweep's seeds 1, 3
         * and 4 (not told within 1.1x: 90.7 -> 90.3 %, 86.3 -> 86.0,
         * 86.0 -> 85.7) */
        const int lagging = (ramping && a_meas * a_cmd >= 0.0 &&
                             fabs(a_meas) * DETECT_RATIO < fabs(a_cmd) && flat) ||
                            closing;
        /* the robot follows a ramp at the limit: the firmware may allow
         * more (one DETECT_MARGIN below the limit would fail this) */
        const int keeping_up = fabs(a_cmd) >= 0.9 * limit && fabs(a_meas) >= KEEPUP_SHARE * limit &&
                               a_meas * a_cmd > 0.0;
        fw->lagging_now[i] = lagging || (ramping && a_meas * a_cmd < 0.0);
        if (lagging) {
            if (fw->mismatch_run[i] == 0 || fabs(a_meas) > fw->run_peak[i])
                fw->run_peak[i] = fabs(a_meas);
            if (++fw->mismatch_run[i] >= DETECT_RUN)
                lower_limit(c, i,
                            fmax(DETECT_MARGIN * fw->run_peak[i],
                                 delay_not_short(c) ? 0.0 : LAG_RUN_FLOOR * s->max_accel[i]));
        } else {
            fw->mismatch_run[i] = 0;
        }
        if (closing && delay_not_short(c)) {
            if (fw->closing_hits[i] == 0 || closing_rate > fw->closing_peak[i])
                fw->closing_peak[i] = closing_rate;
            fw->closing_hits[i]++;
            fw->closing_age[i] = 0;
            if (fw->closing_hits[i] >= CLOSING_HITS)
                lower_limit(c, i, DETECT_MARGIN * fw->closing_peak[i]);
        } else if (fw->closing_hits[i] > 0 && ++fw->closing_age[i] > CLOSING_MEMORY) {
            fw->closing_hits[i] = 0;
        }
        fw->judged_run[i] = ramping && !lagging && a_meas * a_cmd > 0.0 ? fw->judged_run[i] + 1 : 0;
        if (fw->judged_run[i] >= DETECT_RUN) fw->limit_judged[i] = 1;
        fw->keepup_run[i] = keeping_up ? fw->keepup_run[i] + 1 : 0;
        if (fw->keepup_run[i] >= KEEPUP_RUN && limit < s->max_accel[i]) {
            const double raised = DETECT_RAISE * limit;
            fw->accel_limit[i] = raised < s->max_accel[i] ? raised : s->max_accel[i];
            fw->limit_judged[i] = 1;
            fw->keepup_run[i] = 0;
            fw->closing_hits[i] = 0;
        }
    }
}

/* One recursive least squares step of y = a . phi with forgetting;
 * returns the a priori error. */
static double fit3(double a[3], double p[3][3], const double phi[3], double y)
{
    double pphi[3], denom = DELAY_FORGETTING, err = y;
    int r, q;
    for (r = 0; r < 3; ++r) {
        pphi[r] = p[r][0] * phi[0] + p[r][1] * phi[1] + p[r][2] * phi[2];
        denom += phi[r] * pphi[r];
        err -= a[r] * phi[r];
    }
    for (r = 0; r < 3; ++r) a[r] += pphi[r] / denom * err;
    for (r = 0; r < 3; ++r)
        for (q = 0; q < 3; ++q) {
            const double v = (p[r][q] - pphi[r] * pphi[q] / denom) / DELAY_FORGETTING;
            p[r][q] = r == q ? nasmc_clamp(v, 1e-6, 1e3) : nasmc_clamp(v, -1e3, 1e3);
        }
    return err;
}

/* The third sign of a lower limit, for a robot so sluggish that its
 * speeds never show a ramp's shape (the first two signs): over the
 * model's ramps, a lower candidate explains the speeds clearly better
 * than the limit in effect. On the angular channel too, where a corner's
 * ramp is short and the robot's own lag (theta2) shapes it: there the
 * limit goes to the top of the winning candidate's cell, not to the
 * candidate, since a limit below the firmware's costs more than one above
 * it (seed 3 case 48 blended, not told: 3.02 rad/s^2 found as 2.43, 26 ->
 * 142 mm; at the top of the cell 2.74 and 34 mm). On the linear channel
 * the keep-up raise corrects a low limit, and the top of the cell on both
 * channels lost (seeds 1, 3, 4, 11-13 not told blended: above 1.5x the
 * best peer 12 -> 19 of 1800). */
static void lower_by_evidence(nasmc_controller *c, int i)
{
    nasmc_firmware_state *fw = &c->state.fw;
    const int now = nearest_candidate(fw, i, fw->accel_limit[i]);
    int m, lowest = now;
    fw->ramp_weight[i] = EVIDENCE_FORGETTING * fw->ramp_weight[i] + 1.0;
    for (m = now + 1; m < NASMC_LIMIT_CANDIDATES; ++m)
        if (fw->ramp_residual[m][i] < fw->ramp_residual[lowest][i]) lowest = m;
    if (lowest == now || fw->ramp_weight[i] < EVIDENCE_MIN ||
        !(fw->ramp_residual[lowest][i] * DELAY_MARGIN < fw->ramp_residual[now][i])) {
        fw->lower_run[i] = 0;
        return;
    }
    if (++fw->lower_run[i] >= LOWER_CONFIRM) {
        const double top_of_cell = i == 1 ? 1.0 / sqrt(LIMIT_GRID_RATIO) : 1.0;
        fw->lower_run[i] = 0;
        lower_limit(c, i, candidate_limit(c, i, lowest) * top_of_cell);
    }
}

/* Each candidate limit's lag model at the delay in effect. */
static void weigh_limits(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    nasmc_firmware_state *fw = &c->state.fw;
    int i, m, ramping[2];
    if (fw->hist_count < 2) return;
    if (fw->weighed < LOWER_WARMUP) fw->weighed++;
    for (i = 0; i < 2; ++i)
        ramping[i] = fw->hist_count > NASMC_DETECT_WINDOW && fw->weighed >= LOWER_WARMUP &&
                     fabs(fw->v_hist[0][i] - fw->v_hist[NASMC_DETECT_WINDOW][i]) >=
                         DETECT_RAMP * fw->accel_limit[i] * NASMC_DETECT_WINDOW * s->t0;
    for (m = 0; m < NASMC_LIMIT_CANDIDATES; ++m)
        for (i = 0; i < 2; ++i) {
            const double phi[3] = {fw->limit_applied[m][i], fw->x_hist[1][i], 1.0};
            const double y = fw->x_hist[0][i] - fw->x_hist[1][i];
            const double err = fit3(fw->limit_fit[m][i], fw->limit_cov[m][i], phi, y);
            double r = DELAY_FORGETTING * fw->limit_residual[m][i] + err * err;
            fw->limit_residual[m][i] = isfinite(r) ? r : 0.0;
            if (ramping[i]) {
                r = EVIDENCE_FORGETTING * fw->ramp_residual[m][i] + err * err;
                fw->ramp_residual[m][i] = isfinite(r) ? r : 0.0;
            }
        }
    for (i = 0; i < 2; ++i) {
        int now, best;
        if (ramping[i]) lower_by_evidence(c, i);
        now = best = nearest_candidate(fw, i, fw->accel_limit[i]);
        for (m = 0; m < now; ++m)
            if (fw->limit_residual[m][i] < fw->limit_residual[best][i]) best = m;
        if (best > now - 2 ||
            !(fw->limit_residual[best][i] * DELAY_MARGIN < fw->limit_residual[now][i])) {
            fw->raise_run[i] = 0;
            continue;
        }
        /* a higher limit explains the speeds clearly better, for long
         * enough: the limit in effect was lowered on a slow robot */
        if (++fw->raise_run[i] >= DELAY_CONFIRM) {
            const double raised = candidate_limit(c, i, best + 1);
            if (raised > fw->accel_limit[i]) fw->accel_limit[i] = raised;
            fw->raise_run[i] = 0;
        }
    }
}

/* A g_hat the old delay estimate taught down (the robot looked weaker)
 * may move again as at the start: below 2 g_min, its entry of P goes back
 * to p0, within the cap on trace(P) that the fit keeps. */
static void reopen_g_hat(nasmc_controller *c, int i)
{
    const nasmc_settings *s = &c->settings;
    double(*p)[NASMC_RLS_PARAMS] = c->state.rls_cov[i];
    double *pg = &p[NASMC_RLS_PARAMS - 1][NASMC_RLS_PARAMS - 1];
    double trace = 0.0, raise = s->rls_initial_covariance - *pg;
    int j;
    if (!(c->state.w_g[i] < 2.0 * nasmc_settings_g_min(s)) || !(raise > 0.0)) return;
    for (j = 0; j < NASMC_RLS_PARAMS; ++j) trace += p[j][j];
    if (raise > s->rls_max_trace - trace) raise = s->rls_max_trace - trace;
    if (raise > 0.0) *pg += raise;
}

/* Each candidate delay j predicts x(k) - x(k-1) = b_j (v_j(k-1) - x(k-1))
 * with its own firmware model v_j and a gain b_j fitted online; the
 * candidate whose a priori errors are smallest is the delay. */
static void estimate_delay(nasmc_controller *c)
{
    const nasmc_settings *s = &c->settings;
    nasmc_firmware_state *fw = &c->state.fw;
    int i, j, best = 0;
    if (fw->hist_count < 2) return;
    for (j = 0; j <= NASMC_MAX_DELAY_STEPS; ++j) {
        double residual = 0.0;
        for (i = 0; i < 2; ++i) {
            const double w = 1.0 / (s->max_speed[i] * s->max_speed[i]);
            const double z = fw->cand_applied[j][i] - fw->x_hist[1][i];
            const double y = fw->x_hist[0][i] - fw->x_hist[1][i];
            const double err = y - fw->cand_gain[j][i] * z;
            const double p = fw->cand_cov[j][i];
            const double k = p * z / (DELAY_FORGETTING + z * p * z);
            residual += w * err * err;
            fw->cand_gain[j][i] = nasmc_clamp(fw->cand_gain[j][i] + k * err, 0.0, 1.0);
            fw->cand_cov[j][i] = nasmc_clamp((p - k * z * p) / DELAY_FORGETTING, 1e-6, 1e3);
        }
        fw->cand_residual[j] = DELAY_FORGETTING * fw->cand_residual[j] + residual;
        if (!isfinite(fw->cand_residual[j])) fw->cand_residual[j] = 0.0;
    }
    /* while the robot does not follow the firmware model, no candidate
     * can be judged */
    if (s->delay_steps != NASMC_DELAY_AUTO || fw->lagging_now[0] || fw->lagging_now[1]) return;
    for (j = 1; j <= NASMC_MAX_DELAY_STEPS; ++j)
        if (fw->cand_residual[j] < fw->cand_residual[best]) best = j;
    if (best == fw->delay) {
        fw->candidate_count = 0;
        return;
    }
    /* confirmed by direction, not by candidate: two neighbours that both
     * beat the delay in effect (3 and 4 when it is 1) take turns as the
     * best */
    if ((best > fw->delay) == (fw->delay_candidate > fw->delay) && fw->candidate_count > 0) {
        fw->candidate_count++;
        fw->delay_candidate = best;
    } else {
        fw->delay_candidate = best;
        fw->candidate_count = 1;
        fw->delay_margin_seen = 0;
    }
    /* The margin needs to hold once in the run, not at its end: the start
     * and the corners tell the candidates apart, the straights and arcs
     * between them hardly, where a smooth command (the peers') makes
     * neighbouring delays look alike. */
    if (fw->cand_residual[best] * DELAY_MARGIN < fw->cand_residual[fw->delay])
        fw->delay_margin_seen = 1;
    if (fw->candidate_count >= DELAY_CONFIRM && fw->delay_margin_seen) {
        /* Up straight to the best: predicting too far costs less than too
         * short. Down one sample at a time: a misjudged transient costs one
         * step of prediction, and a real change is followed within seconds
         * (straight down, seed 1 case 158 went from 3 to 0 at a corner). */
        const int d = best > fw->delay ? best : fw->delay - 1;
        fw->delay = d;
        best = d;
        fw->candidate_count = 0;
        /* the regressors of the old delay are wrong for a few samples */
        for (i = 0; i < 2; ++i)
            if (fw->quiet[i] < best + 2) fw->quiet[i] = best + 2;
        for (i = 0; i < 2; ++i) reopen_g_hat(c, i);
    }
}

void nasmc_firmware_observe(nasmc_controller *c, const double x[2], int learn[2])
{
    nasmc_firmware_state *fw = &c->state.fw;
    int i, j;
    if (fw->resync) {
        /* After a stop of unknown length the firmware's setpoint is best
         * known from the speed it drives: the history restarts there. */
        for (i = 0; i < 2; ++i) {
            fw->applied[i] = nasmc_clamp(x[i], -c->settings.max_speed[i], c->settings.max_speed[i]);
            for (j = 0; j <= NASMC_DETECT_WINDOW + 1; ++j) fw->x_hist[j][i] = x[i];
            for (j = 0; j <= NASMC_DETECT_WINDOW; ++j) {
                fw->v_hist[j][i] = fw->applied[i];
            }
        }
        for (j = 0; j <= NASMC_MAX_DELAY_STEPS; ++j)
            for (i = 0; i < 2; ++i) fw->cand_applied[j][i] = fw->applied[i];
        for (j = 0; j < NASMC_LIMIT_CANDIDATES; ++j)
            for (i = 0; i < 2; ++i) fw->limit_applied[j][i] = fw->applied[i];
        fw->hist_count = 1;
        fw->resync = 0;
    } else {
        push_history(fw, x);
        if (c->settings.detect_limits) {
            weigh_limits(c);
            detect_limits(c);
        }
        estimate_delay(c);
    }
    for (i = 0; i < 2; ++i) {
        learn[i] = fw->quiet[i] == 0 && !nasmc_firmware_lagging(c, i);
        if (fw->quiet[i] > 0) fw->quiet[i]--;
    }
}
