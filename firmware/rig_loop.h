/* The rig's 1 kHz loop: encoder counts -> estimator -> command generator -> controller
 * -> motor voltages. This file and rig_loop.c are the part a firmware team copies.
 *
 * Float (heli3dof_f32_*, the target) by default; -DRIG_DOUBLE selects the double
 * functions (heli3dof_*), the host reference the PIL test compares the target with.
 */
#ifndef RIG_LOOP_H
#define RIG_LOOP_H

#include <stdint.h>

#ifdef RIG_DOUBLE
#include "heli3dof.h"
typedef double rig_real;
#define RIG_NS HELI3DOF_ESTIMATOR_NS
#define RIG_NQE HELI3DOF_ESTIMATOR_NQ
#define RIG_NQR HELI3DOF_REFERENCE_NQ
#else
#include "heli3dof_f32.h"
typedef float rig_real;
#define RIG_NS HELI3DOF_F32_ESTIMATOR_NS
#define RIG_NQE HELI3DOF_F32_ESTIMATOR_NQ
#define RIG_NQR HELI3DOF_F32_REFERENCE_NQ
#endif

/* Statuses that leave no usable command (the controller's u is 0 then): the tick
 * holds the previous voltages and counts a fault. E_COS_PHI and E_THRUST leave a
 * degraded but usable command; E_THRUST_LIMIT (128) is the voltage clamp. */
#define RIG_NO_COMMAND HELI3DOF_NO_COMMAND   /* the generated header's mask */

/* Plausibility of the estimate: an estimated elevation or roll beyond RIG_ANGLE_MAX rad
 * (half a turn; the rig's stops are well inside it), or not a number, is a sensor or
 * estimator fault, not a state: the tick holds the previous voltages before the
 * controller, keeps the estimator's and command generator's state, counts a fault and an
 * implausible tick and returns RIG_E_IMPLAUSIBLE (a bit above the generated statuses).
 * It also keeps sinf/cosf in their cheap argument range (below about 201 rad) in the
 * controller and in the next tick's estimator. */
#define RIG_ANGLE_MAX 3.14159265358979
#define RIG_E_IMPLAUSIBLE 256

/* Counts per revolution of travel (psi), elevation (theta), pitch/roll (phi). */
#define RIG_COUNTS_PSI 8192
#define RIG_COUNTS_THETA 4096
#define RIG_COUNTS_PHI 4096

/* Everything the loop keeps between ticks (no other mutable state). */
typedef struct {
    rig_real p[9];             /* the law's parameters (checked by rig_start) */
    rig_real phys[9];          /* l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max */
    rig_real qe[RIG_NQE];      /* estimator settings (dt, f_psi, f_theta, f_phi, zeta) */
    rig_real qr[RIG_NQR];      /* command generator settings */
    rig_real s[RIG_NS];        /* estimator state */
    rig_real ref[10];          /* command: psib_c and 4 derivatives, thb_c and 4 derivatives */
    rig_real u_written[2];     /* the inputs the motors were given over the last tick */
    rig_real V[2];             /* the voltages written last (held on a fault) */
    uint32_t ticks, faults, saturations;
    uint32_t implausible;      /* the faults that were an implausible estimate */
} rig_loop;

/* Checks p (params_check, its family's range rule), starts the estimator on the
 * counts and the command at rest on the measured flat outputs, and sets the
 * voltages to hover (u = (Omega2, 0)). Returns 0, or the failing status: then the
 * loop must not run (rig_tick refuses with HELI3DOF_E_PARAM). */
int rig_start(rig_loop *loop, const rig_real p[9], const rig_real phys[9],
              const rig_real qe[RIG_NQE], const rig_real qr[RIG_NQR], const int32_t counts[3]);

/* One tick (every qe[0] s, from the timer interrupt): the counts read now and the
 * set-point (psib, thb) in rad; writes the voltages to apply until the next tick.
 * Returns the OR of the statuses (RIG_NO_COMMAND bits or RIG_E_IMPLAUSIBLE: V holds
 * the previous voltages and the estimator and command keep their state). */
int rig_tick(rig_loop *loop, const int32_t counts[3], const rig_real setpoint[2],
             rig_real V[2]);

#endif
