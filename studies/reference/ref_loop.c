/* Hand-written oracle of the firmware's closed loop (firmware/loop.c), in double.
 *
 * The same scenario as loop.c's header states it, written again without any
 * generated code: the law is ref_controller (hand-written Eqs. 55-65), the
 * plant ref_plant (Eqs. 1-3), the commands use d^n/dt^n sin(w t) =
 * w^n sin(w t + n pi/2), the flat outputs are psib = psi - eps sin(phi) and
 * thb = theta + eps cos(phi) (Eqs. 11-12).
 *   psib_c(t) = (pi/2) sin(pi t / 20),  thb_c(t) = (pi/9) (1 + sin(pi t / 40))
 *   p = (0.05, 1.3, 0.1, 1, 2, 1, 4, 6, 4); x(0) = (0, 0, pi/9 - 0.05, 0, 0, 0)
 *   1 kHz: u = law(x(t_k), ref(t_k)) held over one classic RK4 step of 1 ms.
 * Prints what loop.c prints: "S t psi theta phi u_s u_d" every 100 ms, then
 * "FINAL e_psib e_thb status" at t = 40 s and "DONE".
 */
#include <math.h>
#include <stdio.h>

#include "ref_controller.h"

static const double PAR[9] = {0.05, 1.3, 0.1, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0};
static const double HALF_PI = 1.57079632679489661923;

/* amplitude * d^n/dt^n sin(w t) for n = 0..4, into out[0..4] */
static void sine_derivatives(double amplitude, double w, double t, double out[5])
{
    double wn = 1.0;
    int n;
    for (n = 0; n < 5; ++n) {
        out[n] = amplitude * wn * sin(w * t + n * HALF_PI);
        wn *= w;
    }
}

static void commands(double t, double ref[10])
{
    const double pi = 2.0 * HALF_PI;
    sine_derivatives(pi / 2.0, pi / 20.0, t, ref);
    sine_derivatives(pi / 9.0, pi / 40.0, t, ref + 5);
    ref[5] += pi / 9.0;
}

/* x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4) with u constant; returns the plant's status bits */
static int rk4(double x[6], const double u[2], double h)
{
    double k[4][6], y[6];
    const double at[4] = {0.0, 0.5, 0.5, 1.0}, weight[4] = {1.0, 2.0, 2.0, 1.0};
    int s, i, status = 0;
    for (s = 0; s < 4; ++s) {
        for (i = 0; i < 6; ++i)
            y[i] = s == 0 ? x[i] : x[i] + at[s] * h * k[s - 1][i];
        status |= ref_plant(y, u, PAR, k[s]);
    }
    for (i = 0; i < 6; ++i) {
        double sum = 0.0;
        for (s = 0; s < 4; ++s)
            sum += weight[s] * k[s][i];
        x[i] += h / 6.0 * sum;
    }
    return status;
}

int main(void)
{
    const long steps = 40000, every = 100;
    const double h = 1e-3;
    double x[6] = {0.0, 0.0, 2.0 * HALF_PI / 9.0 - PAR[0], 0.0, 0.0, 0.0}, ref[10], u[2];
    int status = 0;
    long k;
    for (k = 0; k <= steps; ++k) {
        const double t = (double)k * h;
        commands(t, ref);
        status |= ref_controller(x, ref, PAR, u);
        if (k % every == 0)
            printf("S %.3f %.9e %.9e %.9e %.9e %.9e\n", t, x[0], x[2], x[4], u[0], u[1]);
        if (k < steps)
            status |= rk4(x, u, h);
    }
    printf("FINAL %.9e %.9e %d\nDONE\n", x[0] - PAR[0] * sin(x[4]) - ref[0],
           x[2] + PAR[0] * cos(x[4]) - ref[5], status);
    return status != 0;
}
