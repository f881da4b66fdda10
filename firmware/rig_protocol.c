/* The line protocol of the rig loop (rig_protocol.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rig_protocol.h"
#include "rig_params.h"

#ifdef RIG_DOUBLE
#define STRTOR strtod
#else
#define STRTOR strtof
#endif

static const rig_real P[RIG_NP] = RIG_P_INIT;
static const rig_real PHYS[9] = RIG_PHYS_INIT;
static const rig_real QE[RIG_NQE] = RIG_QE_INIT;
static const rig_real QR[RIG_NQR] = RIG_QR_INIT;

/* n unsigned integers (each fitting 32 bits), then m reals, nothing after: 1, else 0. */
static int fields(const char *s, uint32_t *u, int n, rig_real *r, int m)
{
    char *end;
    for (int i = 0; i < n; ++i) {
        while ((*s == ' ') || (*s == '\t')) {
            ++s;
        }
        if ((*s < '0') || (*s > '9')) {
            return 0;
        }
        const unsigned long long v = strtoull(s, &end, 10);
        if ((end == s) || (v > 0xFFFFFFFFull)) {
            return 0;
        }
        u[i] = (uint32_t)v;
        s = end;
    }
    for (int i = 0; i < m; ++i) {
        r[i] = STRTOR(s, &end);
        if (end == s) {
            return 0;
        }
        s = end;
    }
    while ((*s == ' ') || (*s == '\t') || (*s == '\r') || (*s == '\n')) {
        ++s;
    }
    return *s == '\0';
}

void rig_app_tick(rig_app *app)
{
    app->status = rig_tick(&app->loop, app->raw, app->setpoint, app->V);
}

/* The voltages the loop holds now, in channel order (after a start or a re-arm). */
static void voltages_now(rig_app *app)
{
    app->V[RIG_MOTOR_FRONT] = app->loop.V[0];
    app->V[RIG_MOTOR_REAR] = app->loop.V[1];
}

static void answer(const rig_app *app, char *out, size_t n)
{
    (void)snprintf(out, n, "%.9g %.9g %s %lu %.9g %.9g", (double)app->V[0], (double)app->V[1],
                   rig_state_name(app->loop.state), (unsigned long)app->status,
                   (double)app->loop.ref[0], (double)app->loop.ref[5]);
}

rig_line_kind rig_app_line(rig_app *app, const char *line, char *out, size_t n,
                           void (*run_tick)(rig_app *app))
{
    const rig_loop *l = &app->loop;
    if (strncmp(line, "quit", 4) == 0) {
        (void)snprintf(out, n, "FINAL %lu %lu %lu %lu %lu %lu %lu %lu", (unsigned long)l->ticks,
                       (unsigned long)l->holds, (unsigned long)l->rejected,
                       (unsigned long)l->implausible, (unsigned long)l->bad_setpoints,
                       (unsigned long)l->saturations, (unsigned long)l->overruns,
                       (unsigned long)l->longest_hold);
        return RIG_LINE_QUIT;
    }
    if (strncmp(line, "rearm", 5) == 0) {
        if (!app->started || !fields(line + 5, app->raw, 3, NULL, 0)) {
            (void)snprintf(out, n, "ERR rearm needs a started loop and three raw counter values");
            return RIG_LINE_ERROR;
        }
        app->status = rig_rearm(&app->loop, app->raw);
        voltages_now(app);
        answer(app, out, n);
        return RIG_LINE_TICK;
    }
    uint32_t raw[3];
    rig_real sp[2];
    if (!fields(line, raw, 3, sp, 2)) {
        (void)snprintf(out, n, "ERR a tick line is RAW_PSI RAW_THETA RAW_PHI SP_PSIB SP_THB "
                       "(three unsigned integers of 32 bits at most, two numbers)");
        return RIG_LINE_ERROR;
    }
    for (int i = 0; i < 3; ++i) {
        app->raw[i] = raw[i];
    }
    app->setpoint[0] = sp[0];
    app->setpoint[1] = sp[1];
    if (!app->started) {
        app->started = 1;
        app->status = rig_start(&app->loop, P, PHYS, QE, QR, raw);
        voltages_now(app);
    } else {
        run_tick(app);
    }
    answer(app, out, n);
    return RIG_LINE_TICK;
}

void rig_app_config(char *out, size_t n)
{
    (void)snprintf(out, n,
                   "rate_hz %d\ncounts_psi %d\ncounts_theta %d\ncounts_phi %d\n"
                   "width_psi %d\nwidth_theta %d\nwidth_phi %d\n"
                   "dir_psi %d\ndir_theta %d\ndir_phi %d\ntheta_rest %.17g\n"
                   "v_min %.9g\nv_max %.9g\nhold_max_ticks %d\nramp_ticks %d\n"
                   "overrun_max %d\nmotor_front %d\nprecision %s\n",
                   RIG_RATE_HZ, RIG_COUNTS_PSI, RIG_COUNTS_THETA, RIG_COUNTS_PHI,
                   RIG_WIDTH_PSI, RIG_WIDTH_THETA, RIG_WIDTH_PHI,
                   RIG_DIR_PSI, RIG_DIR_THETA, RIG_DIR_PHI, (double)RIG_THETA_REST,
                   (double)PHYS[7], (double)PHYS[8], RIG_HOLD_MAX_TICKS, RIG_RAMP_TICKS,
                   RIG_OVERRUN_MAX, RIG_MOTOR_FRONT,
                   (sizeof(rig_real) == sizeof(float)) ? "float" : "double");
}
