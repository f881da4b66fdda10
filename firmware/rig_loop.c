/* The rig's tick (rig_loop.h): the measurement check, the calls of the emitted functions
 * and the fault state; the state is only the rig_loop struct, so the tick may run in a
 * timer interrupt. */
#include <math.h>
#include <stdbool.h>
#include "rig_loop.h"

#ifdef RIG_DOUBLE
#define R(c) c
#else
#define R(c) c##f
#endif

#define TWO_PI R(6.283185307179586)
#define DT ((rig_real)1 / (rig_real)RIG_RATE_HZ)
static const rig_real STEP[3] = {TWO_PI / (rig_real)RIG_COUNTS_PSI,
                                 TWO_PI / (rig_real)RIG_COUNTS_THETA,
                                 TWO_PI / (rig_real)RIG_COUNTS_PHI};   /* rad a count */
static const rig_real DIR[3] = {(rig_real)RIG_DIR_PSI, (rig_real)RIG_DIR_THETA,
                                (rig_real)RIG_DIR_PHI};
static const rig_real LO[3] = {(rig_real)-RIG_PSI_MAX, (rig_real)RIG_THETA_MIN,
                               (rig_real)-RIG_PHI_MAX};
static const rig_real HI[3] = {(rig_real)RIG_PSI_MAX, (rig_real)RIG_THETA_MAX,
                               (rig_real)RIG_PHI_MAX};
/* the largest plausible move of one tick, in counts */
static const rig_real JUMP[3] = {(rig_real)RIG_RATE_MAX_PSI * DT * (rig_real)RIG_COUNTS_PSI / TWO_PI,
                                 (rig_real)RIG_RATE_MAX_THETA * DT * (rig_real)RIG_COUNTS_THETA / TWO_PI,
                                 (rig_real)RIG_RATE_MAX_PHI * DT * (rig_real)RIG_COUNTS_PHI / TWO_PI};
#define REST ((rig_real)RIG_THETA_REST)

/* x[i] in [lo, hi] (false for NaN). */
static bool within(rig_real x, rig_real lo, rig_real hi)
{
    return (x >= lo) && (x <= hi);
}

static rig_real angle(int i, int32_t counts)
{
    const rig_real a = DIR[i] * (rig_real)counts * STEP[i];
    return (i == 1) ? (a + REST) : a;
}

/* The voltages written to the channels: the front rotor on RIG_MOTOR_FRONT. */
static void output(rig_loop *loop, const rig_real Vn[2], rig_real V[2])
{
    loop->V[0] = Vn[0];
    loop->V[1] = Vn[1];
    V[RIG_MOTOR_FRONT] = Vn[0];
    V[RIG_MOTOR_REAR] = Vn[1];
}

static void trip(rig_loop *loop, rig_real V[2])
{
    static const rig_real zero[2] = {R(0.0), R(0.0)};
    loop->state = RIG_TRIPPED;
    loop->u_written[0] = loop->u_written[1] = R(0.0);
    output(loop, zero, V);
}

/* The ramp to 0 V from the voltages Vfrom (law order). */
static void start_ramp(rig_loop *loop, const rig_real Vfrom[2])
{
    loop->state = RIG_RAMP;
    loop->ramp_tick = 0u;
    loop->V_ramp[0] = Vfrom[0];
    loop->V_ramp[1] = Vfrom[1];
}

/* One tick of the ramp: V = V_ramp (1 - k / RIG_RAMP_TICKS), TRIPPED at k = RIG_RAMP_TICKS. */
static void ramp(rig_loop *loop, rig_real V[2])
{
    loop->ramp_tick++;
    if (loop->ramp_tick >= (uint32_t)RIG_RAMP_TICKS) {
        trip(loop, V);
    } else {
        const rig_real f = R(1.0) - (rig_real)loop->ramp_tick / (rig_real)RIG_RAMP_TICKS;
        const rig_real Vn[2] = {loop->V_ramp[0] * f, loop->V_ramp[1] * f};
        output(loop, Vn, V);
    }
}

/* The angles of this tick: each axis's reading if it passes the range and jump checks
 * (then it becomes the encoder's base), else the estimator's own extrapolation
 * s + dt s' (its innovation is then dt^2/2 times the model's acceleration: a prediction).
 * Returns RIG_E_MEASUREMENT if any axis was rejected. */
static uint32_t measure(rig_loop *loop, const uint32_t raw[3], rig_real y[3])
{
    int32_t counts[3];
    uint32_t st = 0u;
    rig_encoder_extend(&loop->enc, raw, counts);
    for (int i = 0; i < 3; ++i) {
        const int64_t d = (int64_t)counts[i] - (int64_t)loop->enc.counts[i];
        const rig_real moved = (rig_real)((d < 0) ? -d : d);
        const rig_real allowed = JUMP[i] * (rig_real)loop->since[i] + (rig_real)RIG_JUMP_SLACK;
        const rig_real a = angle(i, counts[i]);
        if (within(a, LO[i], HI[i]) && (moved <= allowed)) {
            rig_encoder_accept(&loop->enc, i, raw[i], counts[i]);
            loop->since[i] = 1u;
            y[i] = a;
        } else {
            if (loop->since[i] < 0x7FFFFFFFu) {
                loop->since[i]++;
            }
            y[i] = loop->s[2 * i] + loop->qe[0] * loop->s[2 * i + 1];
            st |= RIG_E_MEASUREMENT;
        }
    }
    return st;
}

/* The set-point if it is valid, else the last valid one (RIG_E_SETPOINT). */
static uint32_t take_setpoint(rig_loop *loop, const rig_real sp[2])
{
    uint32_t st = RIG_E_SETPOINT;
    if (within(sp[0], LO[0], HI[0]) && within(sp[1], loop->qr[RIG_NQR - 2], loop->qr[RIG_NQR - 1])) {
        loop->setpoint[0] = sp[0];
        loop->setpoint[1] = sp[1];
        st = 0u;
    }
    return st;
}

/* The estimate the controller gets (every angle within its range, so also not NaN, and
 * the rates finite): the estimator did not diverge. */
static bool plausible(const rig_real xhat[6])
{
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
        const rig_real r = R(fabs)(xhat[2 * i + 1]);
        ok = ok && within(xhat[2 * i], LO[i], HI[i]) && (r <= (rig_real)1e6);
    }
    return ok;
}

uint32_t rig_start(rig_loop *loop, const rig_real p[RIG_NP], const rig_real phys[9],
                   const rig_real qe[RIG_NQE], const rig_real qr[RIG_NQR],
                   const uint32_t raw[3])
{
    rig_real x0[6] = {R(0.0), R(0.0), REST, R(0.0), R(0.0), R(0.0)};
    rig_real y[3] = {R(0.0), REST, R(0.0)}, fo[4], u[2], V[2];
    uint32_t st;
    loop->ticks = loop->holds = loop->rejected = loop->implausible = 0u;
    loop->bad_setpoints = loop->saturations = loop->overruns = loop->longest_hold = 0u;
    loop->hold_run = loop->ramp_tick = loop->overrun_run = 0u;
    for (int i = 0; i < RIG_NP; ++i) {
        loop->p[i] = p[i];
    }
    for (int i = 0; i < 9; ++i) {
        loop->phys[i] = phys[i];
    }
    for (int i = 0; i < RIG_NQE; ++i) {
        loop->qe[i] = qe[i];
    }
    for (int i = 0; i < RIG_NQR; ++i) {
        loop->qr[i] = qr[i];
    }
    for (int i = 0; i < 10; ++i) {
        loop->ref[i] = R(0.0);
    }
    trip(loop, V);
    st = (uint32_t)RIG_F(params_check)(p);
    if (rig_encoder_raw_fits(raw) == 0) {
        st |= RIG_E_START;
    }
    if (st != 0u) {
        return st;
    }
    rig_encoder_zero(&loop->enc, raw);
    loop->since[0] = loop->since[1] = loop->since[2] = 1u;
    st = (uint32_t)RIG_F(estimator_init)(y, p, qe, loop->s);
    st |= (uint32_t)RIG_F(flat_outputs)(x0, p, fo);
    loop->ref[0] = loop->setpoint[0] = fo[0];   /* from rest at the measured flat outputs */
    loop->ref[5] = loop->setpoint[1] = fo[2];
    u[0] = p[1] * R(cos)(REST);                 /* hover: u_s = Omega2 cos theta, u_d = 0 */
    u[1] = R(0.0);
    st |= (uint32_t)RIG_F(voltages)(u, phys, loop->V) & ~RIG_THRUST_LIMIT;
    st |= (uint32_t)RIG_F(inputs_from_voltages)(loop->V, phys, loop->u_written) & ~RIG_THRUST_LIMIT;
    if (st != 0u) {
        trip(loop, V);
    } else {
        loop->state = RIG_RUN;
    }
    return st;
}

uint32_t rig_rearm(rig_loop *loop, const uint32_t raw[3])
{
    uint32_t st = RIG_E_START;
    if (loop->state == RIG_TRIPPED) {
        st = rig_start(loop, loop->p, loop->phys, loop->qe, loop->qr, raw);   /* kept ones */
    }
    return st;
}

/* A tick without a usable command: the previous voltages again. */
static void hold_voltages(rig_loop *loop, rig_real V[2])
{
    const rig_real Vn[2] = {loop->V[0], loop->V[1]};
    output(loop, Vn, V);
}

uint32_t rig_tick(rig_loop *loop, const uint32_t raw[3], const rig_real setpoint[2],
                  rig_real V[2])
{
    rig_real y[3], s_next[RIG_NS], xhat[6], ref_next[10], u[2], u_cmd[2], Vn[2];
    const rig_real V_last[2] = {loop->V[0], loop->V[1]};   /* the voltages written last */
    uint32_t st, est, cmd;
    loop->ticks++;
    if (loop->state == RIG_TRIPPED) {
        trip(loop, V);
        return RIG_E_TRIPPED;
    }
    if (loop->state == RIG_RAMP) {
        ramp(loop, V);
        return (loop->state == RIG_TRIPPED) ? RIG_E_TRIPPED : 0u;
    }
    st = take_setpoint(loop, setpoint);
    if (loop->overrun_run != 0u) {
        st |= RIG_E_OVERRUN;
    }
    st |= measure(loop, raw, y);
    est = (uint32_t)RIG_F(estimator_update)(loop->s, y, loop->u_written, loop->p, loop->qe,
                                            s_next, xhat);
    cmd = est & RIG_NO_COMMAND;
    if ((cmd != 0u) || !plausible(xhat)) {
        st |= RIG_E_IMPLAUSIBLE;          /* the estimate is kept out of the state */
        loop->implausible++;
    } else {
        for (int i = 0; i < RIG_NS; ++i) {
            loop->s[i] = s_next[i];       /* the estimator runs through every other fault */
        }
        cmd = (uint32_t)RIG_F(reference_update)(loop->ref, loop->setpoint, loop->qr, ref_next);
        if ((cmd & RIG_NO_COMMAND) == 0u) {
            for (int i = 0; i < 10; ++i) {
                loop->ref[i] = ref_next[i];
            }
            cmd |= (uint32_t)RIG_F(controller)(xhat, loop->ref, loop->p, u);
            /* through the rotor lag the estimator knows (u itself without one) */
            cmd |= (uint32_t)RIG_F(lag_command)(u, loop->s, loop->qe, u_cmd);
        }
        st |= est | cmd;
    }
    if ((st & (RIG_E_IMPLAUSIBLE | RIG_NO_COMMAND)) != 0u) {
        hold_voltages(loop, V);
    } else {
        const uint32_t sv = (uint32_t)RIG_F(voltages)(u_cmd, loop->phys, Vn);   /* clamped */
        if ((sv & RIG_THRUST_LIMIT) != 0u) {
            loop->saturations++;
        }
        /* the inputs the clamped voltages give: the estimator predicts with them next tick */
        (void)RIG_F(inputs_from_voltages)(Vn, loop->phys, loop->u_written);
        output(loop, Vn, V);
        st |= sv;
    }
    if ((st & RIG_E_SETPOINT) != 0u) {
        loop->bad_setpoints++;
    }
    if ((st & RIG_E_MEASUREMENT) != 0u) {
        loop->rejected++;
    }
    if ((st & (RIG_E_MEASUREMENT | RIG_E_IMPLAUSIBLE | RIG_NO_COMMAND)) != 0u) {
        loop->hold_run++;
        if (loop->hold_run > (uint32_t)RIG_HOLD_MAX_TICKS) {
            start_ramp(loop, V_last);     /* this tick is the ramp's first */
            ramp(loop, V);
        } else {
            loop->state = RIG_HOLD;
            loop->holds++;
            if (loop->hold_run > loop->longest_hold) {
                loop->longest_hold = loop->hold_run;
            }
        }
    } else {
        loop->state = RIG_RUN;
        loop->hold_run = 0u;
        RIG_WATCHDOG_KICK();
    }
    return st;
}

void rig_overrun(rig_loop *loop, int overran)
{
    if (overran == 0) {
        loop->overrun_run = 0u;
    } else {
        loop->overruns++;
        loop->overrun_run++;
        if ((loop->overrun_run >= (uint32_t)RIG_OVERRUN_MAX)
            && ((loop->state == RIG_RUN) || (loop->state == RIG_HOLD))) {
            start_ramp(loop, loop->V);
        }
    }
}

const char *rig_state_name(rig_state state)
{
    static const char *const names[4] = {"RUN", "HOLD", "RAMP", "TRIPPED"};
    return names[(int)state & 3];
}
