/* Instruction-count and timing driver for `python -m bench` (studies/bench/callgrind.py, studies/bench/ctime.py).
 *
 * Usage: driver <impl> <calls>   calls <impl> <calls> times, cycling over the
 *                                K-row input table of bench_tables.h
 *        driver check            prints "<impl> <other> <max relative difference>" of
 *                                every compared pair on the table (status codes must agree
 *                                with the equal-footing reference)
 *        driver time <a> <b> <mode> <rounds> <calls>
 *                                interleaved wall time: <rounds> times, <calls> calls of
 *                                <a> then of <b>; prints "round ns_a ns_b" per call. mode
 *                                "throughput": independent calls over the table;
 *                                "latency": each call's input depends on the previous output.
 *
 * <impl> is the C function name (heli3dof_controller, ref_controller, lean_controller,
 * lean_checked_controller, ...).
 * The table (random valid states, studies/reference/sampling.py) is written by
 * studies/bench/cbuild.py into bench_tables.h; the same table feeds every function.
 * Nothing but the call and a cheap sink touches the loop, and each function
 * lives in its own translation unit (no LTO), so nothing is inlined into it. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_tables.h" /* BENCH_K, X[K][6], REF[K][10], P[K][9], U[K][2] */
#include "heli3dof.h"
#include "heli3dof_f32.h"
#include "lean_controller.h"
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
    {"lean_controller", lean_controller, 0, 0},
    {"heli3dof_f32_controller", 0, heli3dof_f32_controller, 0},
    {"ref_f32_controller", 0, ref_f32_controller, 0},
    {"lean_f32_controller", 0, lean_f32_controller, 0},
    {"heli3dof_plant", heli3dof_plant, 0, 1},
    {"ref_plant", ref_plant, 0, 1},
    {"heli3dof_f32_plant", 0, heli3dof_f32_plant, 1},
    {"ref_f32_plant", 0, ref_f32_plant, 1},
    {"lean_checked_controller", lean_checked_controller, 0, 0},
    {"lean_checked_f32_controller", 0, lean_checked_f32_controller, 0},
};
#define N_IMPLS ((int)(sizeof IMPLS / sizeof IMPLS[0]))
/* Compared pairs (indices into IMPLS); the lean one has no statuses to compare. */
static const int PAIRS[][3] = {{0, 1, 1}, {0, 2, 0}, {3, 4, 1}, {3, 5, 0}, {6, 7, 1}, {8, 9, 1},
                               {0, 10, 1}, {3, 11, 1}};
#define N_PAIRS ((int)(sizeof PAIRS / sizeof PAIRS[0]))

static const struct impl *find(const char *name)
{
    int m;
    for (m = 0; m < N_IMPLS; ++m)
        if (strcmp(name, IMPLS[m].name) == 0) return &IMPLS[m];
    return 0;
}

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
    int q, k, i, bad = 0;
    for (q = 0; q < N_PAIRS; ++q) {
        const struct impl *a = &IMPLS[PAIRS[q][0]], *b = &IMPLS[PAIRS[q][1]];
        double worst = 0.0;
        int n_out = a->plant ? 6 : 2;
        for (k = 0; k < BENCH_K; ++k) {
            double oa[6] = {0}, ob[6] = {0};
            int sa = eval(a, k, oa), sb = eval(b, k, ob);
            if (PAIRS[q][2] && sa != sb) bad = 1;
            for (i = 0; i < n_out; ++i) {
                double d = fabs(oa[i] - ob[i]) / fmax(1.0, fabs(ob[i]));
                if (d > worst) worst = d;
            }
        }
        printf("%s %s %.3g\n", a->name, b->name, worst);
    }
    if (bad) fprintf(stderr, "status codes differ between generated and hand-written\n");
    return bad;
}

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
}

/* ns per call of `calls` calls. Latency: the next call's x[0] is x[0] + (u[0] - u[0]),
   which the compiler cannot fold (NaN rules), so each call waits for the previous one. */
static double run(const struct impl *m, int latency, long calls)
{
    long c;
    double t0, acc = 0.0;
    if (m->d) {
        double out[2] = {0}, xin[6];
        t0 = now_ns();
        for (c = 0; c < calls; ++c) {
            const int k = (int)(c % BENCH_K);
            memcpy(xin, X[k], sizeof xin);
            if (latency) xin[0] += out[0] - out[0];
            acc += m->d(xin, REF[k], P[k], out);
        }
        acc += out[0];
    } else {
        float out[2] = {0}, xin[6];
        t0 = now_ns();
        for (c = 0; c < calls; ++c) {
            const int k = (int)(c % BENCH_K);
            memcpy(xin, XF[k], sizeof xin);
            if (latency) xin[0] += out[0] - out[0];
            acc += m->f(xin, REFF[k], PF[k], out);
        }
        acc += out[0];
    }
    bench_sink = acc;
    return (now_ns() - t0) / (double)calls;
}

static int timing(char **argv)
{
    const struct impl *a = find(argv[2]), *b = find(argv[3]);
    const int latency = strcmp(argv[4], "latency") == 0;
    const long rounds = atol(argv[5]), calls = atol(argv[6]);
    long r;
    if (!a || !b || (!latency && strcmp(argv[4], "throughput") != 0)) {
        fprintf(stderr, "time: unknown impl or mode\n");
        return 2;
    }
    run(a, latency, calls), run(b, latency, calls); /* warm-up: caches, PLT binding */
    for (r = 0; r < rounds; ++r) {
        const double ta = run(a, latency, calls), tb = run(b, latency, calls);
        printf("%ld %.4f %.4f\n", r, ta, tb);
    }
    return 0;
}

int main(int argc, char **argv)
{
    int k;
    const struct impl *m;
    for (k = 0; k < BENCH_K; ++k) {
        to_float(XF[k], X[k], 6);
        to_float(REFF[k], REF[k], 10);
        to_float(PF[k], P[k], 9);
        to_float(UF[k], U[k], 2);
    }
    if (argc == 2 && strcmp(argv[1], "check") == 0) return check();
    if (argc == 7 && strcmp(argv[1], "time") == 0) return timing(argv);
    if (argc != 3 || !(m = find(argv[1]))) {
        fprintf(stderr, "usage: %s <impl> <calls> | check | time <a> <b> <mode> <rounds> <calls>\n",
                argv[0]);
        return 2;
    }
    {
        long c, calls = atol(argv[2]);
        double out[6] = {0}, acc = 0.0;
        for (c = 0; c < calls; ++c) acc += eval(m, (int)(c % BENCH_K), out) + out[0];
        bench_sink = acc;
    }
    return 0;
}
