/* The rig's loop: one tick per period from a timer interrupt. Raw encoder counters ->
 * extended counts -> angles -> measurement check -> estimator -> command generator ->
 * controller -> voltages -> fault state. This file, rig_loop.c, rig_encoder.[ch] and
 * rig_config.h are the part a firmware team copies.
 *
 * Float (PFX_f32_*, the target) by default; -DRIG_DOUBLE selects the double functions,
 * for a host reference. RIG_LAW is the emitted law's prefix (default heli3dof), RIG_LAW_UP
 * the same in capitals, RIG_LAW_HEADER its header and RIG_NP the size of its p (the
 * emitted module's P_NAMES), for a law emitted with `heli3dof-derive --prefix PFX`.
 *
 * States (rig_state):
 *   RIG_RUN      fresh measurement and command;
 *   RIG_HOLD     this tick ran without a valid measurement on at least one axis (on the
 *                estimator's prediction there), or without a usable command (the
 *                previous voltages again);
 *   RIG_RAMP     a hold lasted over RIG_HOLD_MAX_TICKS, or RIG_OVERRUN_MAX periods in a
 *                row overran: the voltages go linearly to 0 V over RIG_RAMP_TICKS;
 *   RIG_TRIPPED  V = 0 until rig_rearm; also the state after a refused start.
 * An invalid set-point keeps the last valid one (RIG_E_SETPOINT), not a hold. |V| never
 * exceeds the physical set's voltage range; a counter wrap is not a fault. */
#ifndef RIG_LOOP_H
#define RIG_LOOP_H

#include <stdint.h>
#include "rig_config.h"
#include "rig_encoder.h"

#define RIG_CAT_(a, b) a##b
#define RIG_CAT(a, b) RIG_CAT_(a, b)
#ifndef RIG_LAW
#define RIG_LAW heli3dof
#define RIG_LAW_UP HELI3DOF
#endif
#ifndef RIG_NP
#define RIG_NP 9
#endif

#ifdef RIG_DOUBLE
#ifndef RIG_LAW_HEADER
#define RIG_LAW_HEADER "heli3dof.h"
#endif
typedef double rig_real;
#define RIG_REAL(c) c             /* a literal of rig_real */
#define RIG_F(name) RIG_CAT(RIG_CAT(RIG_LAW, _), name)
#define RIG_C(name) RIG_CAT(RIG_CAT(RIG_LAW_UP, _), name)
#else
#ifndef RIG_LAW_HEADER
#define RIG_LAW_HEADER "heli3dof_f32.h"
#endif
typedef float rig_real;
#define RIG_REAL(c) c##f
#define RIG_F(name) RIG_CAT(RIG_CAT(RIG_LAW, _f32_), name)
#define RIG_C(name) RIG_CAT(RIG_CAT(RIG_LAW_UP, _F32_), name)
#endif
#include RIG_LAW_HEADER

#define RIG_NS RIG_C(ESTIMATOR_NS)
#define RIG_NQE RIG_C(ESTIMATOR_NQ)
#define RIG_NQR RIG_C(REFERENCE_NQ)
/* The generated statuses the loop names (the same bits for every prefix; rig_unit.c checks
 * them against the law's header) and the loop's own, above them. */
#define RIG_NO_COMMAND 57u        /* E_NULL | E_NONFINITE | E_PARAM | E_OVERFLOW: u is 0 */
#define RIG_THRUST_LIMIT 128u     /* E_THRUST_LIMIT: the voltages were clamped */
#define RIG_E_IMPLAUSIBLE 256u    /* the estimate is implausible (a held tick) */
#define RIG_E_MEASUREMENT 512u    /* a reading rejected: out of range or jumped */
#define RIG_E_SETPOINT 1024u      /* the set-point is invalid: the last valid one kept */
#define RIG_E_OVERRUN 2048u       /* the last period overran (rig_overrun) */
#define RIG_E_START 4096u         /* a start refused: a raw value outside its width */
#define RIG_E_TRIPPED 8192u       /* the loop is TRIPPED (V = 0) */

typedef enum { RIG_RUN = 0, RIG_HOLD = 1, RIG_RAMP = 2, RIG_TRIPPED = 3 } rig_state;

/* Everything the loop keeps between ticks (no other mutable state). */
typedef struct {
    rig_real p[RIG_NP];        /* the law's parameters (checked by rig_start) */
    rig_real phys[9];          /* l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max */
    rig_real qe[RIG_NQE];      /* estimator settings (dt, f_psi, f_theta, f_phi, zeta, motor_lag, lag_follow) */
    rig_real qr[RIG_NQR];      /* command generator settings (thb_min, thb_max last) */
    rig_real s[RIG_NS];        /* estimator state */
    rig_real ref[10];          /* command: psib_c and 4 derivatives, thb_c and 4 derivatives */
    rig_real setpoint[2];      /* the last valid set-point */
    rig_real u_written[2];     /* the inputs the motors were given over the last tick */
    rig_real V[2];             /* the voltages written last (law order: front, rear) */
    rig_real V_ramp[2];        /* the voltages the ramp started from */
    rig_encoder enc;           /* the last accepted raw readings */
    uint32_t since[3];         /* ticks since each axis's last accepted reading */
    rig_state state;
    uint32_t hold_run;         /* held ticks in a row */
    uint32_t ramp_tick;        /* ticks into the ramp */
    uint32_t overrun_run;      /* overrun periods in a row */
    uint32_t ticks, holds, rejected, implausible, bad_setpoints, saturations, overruns;
    uint32_t longest_hold;     /* the longest run of held ticks */
} rig_loop;

/* Checks p (its family's params_check) and the raw values (each within its counter's
 * width), zeroes the counts on them (elevation RIG_THETA_REST), starts the estimator
 * there and the command at rest on the measured flat outputs, and sets the voltages to
 * hover. Returns 0 (state RUN), or the failing status (state TRIPPED, V = 0). The
 * settings are kept for rig_rearm either way (they may be the loop's own: loop->p ...). */
uint32_t rig_start(rig_loop *loop, const rig_real p[RIG_NP], const rig_real phys[9],
                   const rig_real qe[RIG_NQE], const rig_real qr[RIG_NQR],
                   const uint32_t raw[3]);

/* Re-arms a TRIPPED loop on the raw values read now (rig_start with the kept settings);
 * a loop in another state is left alone (returns RIG_E_START). */
uint32_t rig_rearm(rig_loop *loop, const uint32_t raw[3]);

/* One tick: the raw counter registers read now and the set-point (psib, thb) in rad;
 * writes the voltages to apply until the next tick, in output channel order (the front
 * rotor on channel RIG_MOTOR_FRONT). Returns the OR of this tick's statuses. */
uint32_t rig_tick(rig_loop *loop, const uint32_t raw[3], const rig_real setpoint[2],
                  rig_real V[2]);

/* Called by the timer interrupt once per period, after the tick: overran != 0 when the
 * period ended before the tick did. RIG_OVERRUN_MAX overruns in a row start the ramp. */
void rig_overrun(rig_loop *loop, int overran);

/* "RUN", "HOLD", "RAMP" or "TRIPPED". */
const char *rig_state_name(rig_state state);

#endif
