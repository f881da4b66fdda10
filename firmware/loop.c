/* The 1 kHz closed loop run on the Cortex-M4F and on the host.
 *
 * PIL scenario (the sinusoid of Fig. 4, 40 s):
 *   thb_c(t)  = 20 deg * (1 + sin(pi t / 40)),   psib_c(t) = 90 deg * sin(pi t / 20)
 *   with their analytic derivatives up to 4th order as the flat-output command ref[10];
 *   p = (epsilon, Omega2, eps1, k1, k2, k3, k4, k5, k6)
 *     = (0.05, 1.3 rad/s^2, 0.1, 1, 2, 1, 4, 6, 4):
 *   epsilon = 0.05 is the planar-VTOL order of magnitude (larger than the lab rig's
 *   0.0072, so the roll coupling the law must handle is stronger), Omega2 = 1.3 rad/s^2
 *   a light rig; fast poles s^2 + k2 s + k1 = (s + 1)^2 on the timescale eps1 (Eqs. 57, 66-67),
 *   slow poles s^4 + k6 s^3 + k5 s^2 + k4 s + k3 = (s + 1)^4 (Eqs. 59, 62-65).
 * Initial state: at rest, psi = phi = 0 and theta = 20 deg - epsilon, so that the
 * flat outputs start on their command (psib(0) = psib_c(0) = 0, thb(0) = thb_c(0)).
 * Step: controller at t_k, u held constant (zero-order hold) over one RK4 step of
 * dt = 1 ms on the plant of Eqs. 1-3. Every 100 steps (401 samples) one line
 *   S t psi theta phi u_s u_d
 * then "FINAL e_psib e_thb status" at t = 40 s.
 * The same scenario then runs the two stateful comparison laws, each after a line
 * "LAW name" with the same sample and FINAL lines; "DONE" ends the output.
 *   dynext: dynamic extension, xi(0) from dynext_init, p = (epsilon, Omega2,
 *     a0..a3, b0..b3): yaw error (s + 1)^4, pitch error (s + 10)^2 (s + 1)^2 (the
 *     main law's fast pair in real time, -1/eps1 twice, and its slowest slow pole twice);
 *   integral: integral action, z(0) = 0, p = (epsilon, Omega2, eps1, k1..k6,
 *     ki_psi, ki_th): pitch (s + 1)^3 in fast time, yaw (s + 1)^5 (each loop's
 *     extra pole on its slowest one).
 * Their controller state s is integrated as firmware does: at each 1 ms sample
 * the law gives u and s_dot from (x(t_k), s(t_k)), u is held over the RK4 step
 * of the plant, and s += dt * s_dot (forward Euler, the simulation's --hold).
 */
#include <stdio.h>
#include "loop.h"

#define PIL_STEPS 40000         /* 40 s at 1 kHz */
#define PIL_SAMPLE_EVERY 100    /* 100 ms */

static const real DT = R(1e-3);
static const real P[9] = {R(0.05), R(1.3), R(0.1), R(1.0), R(2.0),
                          R(1.0), R(4.0), R(6.0), R(4.0)};
static const real P_DYNEXT[10] = {R(0.05), R(1.3), R(1.0), R(4.0), R(6.0), R(4.0),
                                  R(100.0), R(220.0), R(141.0), R(22.0)};
static const real P_INTEGRAL[11] = {R(0.05), R(1.3), R(0.1), R(3.0), R(3.0), R(5.0),
                                    R(10.0), R(10.0), R(5.0), R(1.0), R(1.0)};
static const real PI = R(3.14159265358979323846);

enum pil_law { LAW_TWO_TIMESCALE, LAW_DYNEXT, LAW_INTEGRAL };

/* ref = psib_c, psib_c', ..., psib_c'''', thb_c, thb_c', ..., thb_c''''. */
static void reference(real t, real ref[10])
{
    const real A = PI / R(2.0), wa = PI / R(20.0);  /* psib_c: 90 deg, pi/20 rad/s */
    const real B = PI / R(9.0), wb = PI / R(40.0);  /* thb_c: 20 deg, pi/40 rad/s */
    const real sa = R_SIN(wa * t), ca = R_COS(wa * t);
    const real sb = R_SIN(wb * t), cb = R_COS(wb * t);
    const real wa2 = wa * wa, wb2 = wb * wb;
    ref[0] = A * sa;
    ref[1] = A * wa * ca;
    ref[2] = -A * wa2 * sa;
    ref[3] = -A * wa2 * wa * ca;
    ref[4] = A * wa2 * wa2 * sa;
    ref[5] = B * (R(1.0) + sb);
    ref[6] = B * wb * cb;
    ref[7] = -B * wb2 * sb;
    ref[8] = -B * wb2 * wb * cb;
    ref[9] = B * wb2 * wb2 * sb;
}

/* One RK4 step of Eqs. 1-3 with u held constant. */
static int rk4_step(real x[6], const real u[2])
{
    real k[4][6], xs[6];
    static const real c[3] = {R(0.5), R(0.5), R(1.0)};
    int st = PIL_PLANT(x, u, P, k[0]);
    for (int s = 0; s < 3; ++s) {
        for (int i = 0; i < 6; ++i)
            xs[i] = x[i] + c[s] * DT * k[s][i];
        st |= PIL_PLANT(xs, u, P, k[s + 1]);
    }
    for (int i = 0; i < 6; ++i)
        x[i] += DT / R(6.0) * (k[0][i] + R(2.0) * (k[1][i] + k[2][i]) + k[3][i]);
    return st;
}

/* u and the controller-state derivative s_dot of the law at (x, s, ref). */
static int control(enum pil_law law, const real x[6], const real s[2], const real ref[10],
                   real u[2], real s_dot[2])
{
    switch (law) {
    case LAW_DYNEXT:
        return PIL_DYNEXT(x, s, ref, P_DYNEXT, u, s_dot);
    case LAW_INTEGRAL:
        return PIL_INTEGRAL(x, s, ref, P_INTEGRAL, u, s_dot);
    default:
        s_dot[0] = s_dot[1] = R(0.0);
        return PIL_CONTROLLER(x, ref, P, u);
    }
}

/* The params_check of the law's parameter vector (its family's rule). */
static int params_check(enum pil_law law)
{
    switch (law) {
    case LAW_DYNEXT:
        return PIL_DYNEXT_PARAMS_CHECK(P_DYNEXT);
    case LAW_INTEGRAL:
        return PIL_INTEGRAL_PARAMS_CHECK(P_INTEGRAL);
    default:
        return PIL_PARAMS_CHECK(P);
    }
}

int pil_params_check(void)
{
    return params_check(LAW_TWO_TIMESCALE) | params_check(LAW_DYNEXT) | params_check(LAW_INTEGRAL);
}

/* 40 s of the scenario under one law; prints its samples and FINAL line. Its parameters
   are checked first, once (they do not change during the run): a refused p is not run. */
static int run_law(enum pil_law law, const char *name)
{
    real x[6] = {R(0.0), R(0.0), PI / R(9.0) - P[0], R(0.0), R(0.0), R(0.0)};
    real ref[10], u[2], s[2] = {R(0.0), R(0.0)}, s_dot[2];
    int status = params_check(law);

    if (status != 0) {
        printf("REFUSED %s %d\n", name, status);
        return status;
    }

    if (law == LAW_DYNEXT) {
        reference(R(0.0), ref);
        status |= PIL_DYNEXT_INIT(x, ref, P_DYNEXT, s);
    }
    for (long k = 0; k <= PIL_STEPS; ++k) {
        const real t = (real)k * DT;   /* not accumulated: no drift of the clock */
        reference(t, ref);
        status |= control(law, x, s, ref, u, s_dot);
        if (k % PIL_SAMPLE_EVERY == 0)
            printf("S %.3f %.9e %.9e %.9e %.9e %.9e\n", (double)t, (double)x[0],
                   (double)x[2], (double)x[4], (double)u[0], (double)u[1]);
        if (k < PIL_STEPS) {
            status |= rk4_step(x, u);
            for (int i = 0; i < 2; ++i)
                s[i] += DT * s_dot[i];
        }
    }
    /* flat outputs (psib, psib', thb, thb') of Eqs. 11-12, generated */
    real y[4];
    status |= PIL_FLAT_OUTPUTS(x, P, y);
    const real e_psib = y[0] - ref[0];
    const real e_thb = y[2] - ref[5];
    printf("FINAL %.9e %.9e %d\n", (double)e_psib, (double)e_thb, status);
    return status;
}

int pil_run(void)
{
    int status = 0;
    printf("PIL heli3dof %s dt=%g steps=%d\n", PIL_PRECISION, (double)DT, PIL_STEPS);
    status |= run_law(LAW_TWO_TIMESCALE, "two_timescale");
    printf("LAW dynext\n");
    status |= run_law(LAW_DYNEXT, "dynext");
    printf("LAW integral\n");
    status |= run_law(LAW_INTEGRAL, "integral");
    printf("DONE\n");
    fflush(stdout);
    return status;
}
