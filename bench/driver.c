/* Instruction-count driver for `python -m bench` (bench/callgrind.py).
 *
 * Usage: driver <impl> <calls>   calls <impl> <calls> times, cycling over the
 *                                K-row input table of bench_tables.h
 *        driver check            prints "<pair> <max relative difference>" of
 *                                every generated/hand-written pair on the table
 *
 * <impl> is the C function name (heli3dof_controller, ref_controller, ...).
 * The table (random valid states, tests/reference/sampling.py) is written by
 * bench/cbuild.py into bench_tables.h; the same table feeds every function.
 * Nothing but the call and a cheap sink touches the loop, and each function
 * lives in its own translation unit (no LTO), so nothing is inlined into it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_tables.h" /* BENCH_K, X[K][6], REF[K][10], P[K][9], U[K][2] */
#include "heli3dof.h"
#include "heli3dof_f32.h"
#include "ref_controller.h"

typedef int (*fn_d)(const double *, const double *, const double *, double *);
typedef int (*fn_f)(const float *, const float *, const float *, float *);

static float XF[BENCH_K][6], REFF[BENCH_K][10], PF[BENCH_K][9], UF[BENCH_K][2];
volatile double bench_sink; /* keeps the results alive */

static void to_float(float *dst, const double *src, int n)
{
    int i;
    for (i = 0; i < n; ++i) dst[i] = (float)src[i];
}

static const struct impl {
    const char *name;
    fn_d d;
    fn_f f;
    int plant; /* second argument: 0 = REF table, 1 = U table */
} IMPLS[] = {
    {"heli3dof_controller", heli3dof_controller, 0, 0},
    {"ref_controller", ref_controller, 0, 0},
    {"heli3dof_f32_controller", 0, heli3dof_f32_controller, 0},
    {"ref_f32_controller", 0, ref_f32_controller, 0},
    {"heli3dof_plant", heli3dof_plant, 0, 1},
    {"ref_plant", ref_plant, 0, 1},
    {"heli3dof_f32_plant", 0, heli3dof_f32_plant, 1},
    {"ref_f32_plant", 0, ref_f32_plant, 1},
};
#define N_IMPLS ((int)(sizeof IMPLS / sizeof IMPLS[0]))

/* Evaluates row k of the table with impl m into out[0..5] (as double). */
static int eval(const struct impl *m, int k, double out[6])
{
    int i, st;
    if (m->d) return m->d(X[k], m->plant ? U[k] : REF[k], P[k], out);
    {
        float o[6] = {0};
        st = m->f(XF[k], m->plant ? UF[k] : REFF[k], PF[k], o);
        for (i = 0; i < 6; ++i) out[i] = o[i];
    }
    return st;
}

static int check(void)
{
    int m, k, i, bad = 0;
    for (m = 0; m < N_IMPLS; m += 2) {
        double worst = 0.0;
        int n_out = IMPLS[m].plant ? 6 : 2;
        for (k = 0; k < BENCH_K; ++k) {
            double a[6] = {0}, b[6] = {0};
            if (eval(&IMPLS[m], k, a) != eval(&IMPLS[m + 1], k, b)) bad = 1;
            for (i = 0; i < n_out; ++i) {
                double d = fabs(a[i] - b[i]) / fmax(1.0, fabs(b[i]));
                if (d > worst) worst = d;
            }
        }
        printf("%s %.3g\n", IMPLS[m].name, worst);
    }
    if (bad) fprintf(stderr, "status codes differ between generated and hand-written\n");
    return bad;
}

int main(int argc, char **argv)
{
    int m, k;
    for (k = 0; k < BENCH_K; ++k) {
        to_float(XF[k], X[k], 6);
        to_float(REFF[k], REF[k], 10);
        to_float(PF[k], P[k], 9);
        to_float(UF[k], U[k], 2);
    }
    if (argc == 2 && strcmp(argv[1], "check") == 0) return check();
    if (argc != 3) {
        fprintf(stderr, "usage: %s <impl> <calls> | check\n", argv[0]);
        return 2;
    }
    for (m = 0; m < N_IMPLS; ++m) {
        if (strcmp(argv[1], IMPLS[m].name) == 0) {
            long c, calls = atol(argv[2]);
            double out[6] = {0}, acc = 0.0;
            for (c = 0; c < calls; ++c) {
                acc += eval(&IMPLS[m], (int)(c % BENCH_K), out) + out[0];
            }
            bench_sink = acc;
            return 0;
        }
    }
    fprintf(stderr, "unknown impl %s\n", argv[1]);
    return 2;
}
