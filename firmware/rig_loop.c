/* The rig's 1 kHz tick (rig_loop.h): calls of the emitted functions and a plausibility
 * check of the estimate; the state is only the rig_loop struct, so the tick may run in a
 * timer interrupt. */
#include <math.h>
#include "rig_loop.h"

#ifdef RIG_DOUBLE
#define R(c) c
#define F(name) heli3dof_##name
#else
#define R(c) c##f
#define F(name) heli3dof_f32_##name
#endif

#define TWO_PI R(6.283185307179586)
static const rig_real STEP[3] = {TWO_PI / (rig_real)RIG_COUNTS_PSI,
                                 TWO_PI / (rig_real)RIG_COUNTS_THETA,
                                 TWO_PI / (rig_real)RIG_COUNTS_PHI};   /* rad a count */

#define ANGLE_MAX ((rig_real)RIG_ANGLE_MAX)

/* The estimate the controller gets (elevation, roll) and the roll the estimator keeps,
 * each within [-RIG_ANGLE_MAX, RIG_ANGLE_MAX] (false for NaN): three comparisons. */
static int plausible(const rig_real xhat[6], const rig_real s_next[RIG_NS])
{
    return R(fabs)(xhat[2]) <= ANGLE_MAX && R(fabs)(xhat[4]) <= ANGLE_MAX
           && R(fabs)(s_next[4]) <= ANGLE_MAX;
}

/* No command this tick: the previous voltages again, the state kept, a fault counted. */
static int hold(rig_loop *loop, rig_real V[2], int st)
{
    loop->faults++;
    V[0] = loop->V[0];
    V[1] = loop->V[1];
    return st;
}

static void angles(const int32_t counts[3], rig_real y[3])
{
    for (int i = 0; i < 3; ++i)
        y[i] = (rig_real)counts[i] * STEP[i];
}

int rig_start(rig_loop *loop, const rig_real p[9], const rig_real phys[9],
              const rig_real qe[RIG_NQE], const rig_real qr[RIG_NQR], const int32_t counts[3])
{
    rig_real y[3], x0[6] = {0}, fo[4], u[2];
    int st = F(params_check)(p);
    loop->ticks = loop->faults = loop->saturations = loop->implausible = 0;
    loop->V[0] = loop->V[1] = loop->u_written[0] = loop->u_written[1] = R(0.0);
    loop->p[2] = R(0.0);                 /* eps1 = 0: rig_tick refuses until a good start */
    if (st != HELI3DOF_OK)
        return st;
    for (int i = 0; i < 9; ++i) {
        loop->p[i] = p[i];
        loop->phys[i] = phys[i];
    }
    for (int i = 0; i < RIG_NQE; ++i)
        loop->qe[i] = qe[i];
    for (int i = 0; i < RIG_NQR; ++i)
        loop->qr[i] = qr[i];
    angles(counts, y);
    st = F(estimator_init)(y, p, qe, loop->s);
    x0[0] = y[0]; x0[2] = y[1]; x0[4] = y[2];
    st |= F(flat_outputs)(x0, p, fo);
    for (int i = 0; i < 10; ++i)
        loop->ref[i] = R(0.0);
    loop->ref[0] = fo[0];                /* from rest at the measured flat outputs */
    loop->ref[5] = fo[2];
    u[0] = p[1];                         /* hover: u_s = Omega2, u_d = 0 */
    u[1] = R(0.0);
    st |= F(voltages)(u, phys, loop->V) & ~HELI3DOF_E_THRUST_LIMIT;
    st |= F(inputs_from_voltages)(loop->V, phys, loop->u_written) & ~HELI3DOF_E_THRUST_LIMIT;
    if (st != HELI3DOF_OK)
        loop->p[2] = R(0.0);
    return st;
}

int rig_tick(rig_loop *loop, const int32_t counts[3], const rig_real setpoint[2],
             rig_real V[2])
{
    rig_real y[3], s_next[RIG_NS], xhat[6], ref_next[10], u[2], Vn[2];
    int st;
    loop->ticks++;
    angles(counts, y);
    st = F(estimator_update)(loop->s, y, loop->u_written, loop->p, loop->qe, s_next, xhat);
    if (!plausible(xhat, s_next)) {      /* before the controller's sinf/cosf */
        loop->implausible++;
        return hold(loop, V, st | RIG_E_IMPLAUSIBLE);
    }
    st |= F(reference_update)(loop->ref, setpoint, loop->qr, ref_next);
    st |= F(controller)(xhat, ref_next, loop->p, u);
    if (st & RIG_NO_COMMAND)             /* no command: hold, keep the state */
        return hold(loop, V, st);
    for (int i = 0; i < RIG_NS; ++i)
        loop->s[i] = s_next[i];
    for (int i = 0; i < 10; ++i)
        loop->ref[i] = ref_next[i];
    const int sv = F(voltages)(u, loop->phys, Vn);   /* clamped to [V_min, V_max] */
    if (sv & HELI3DOF_E_THRUST_LIMIT)
        loop->saturations++;
    /* the inputs the clamped voltages give: the estimator predicts with them next tick */
    (void)F(inputs_from_voltages)(Vn, loop->phys, loop->u_written);
    loop->V[0] = V[0] = Vn[0];
    loop->V[1] = V[1] = Vn[1];
    return st | sv;
}
