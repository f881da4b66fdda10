/* Instruction-count driver of the laws compared in docs/comparison.md
 * (studies/bench/comparison.py, counted by studies/bench/callgrind.py like studies/bench/driver.c).
 *
 * Usage: comparison_driver <function> <calls>   calls the generated <function>
 *        (heli3dof_controller, heli3dof_dynext_controller, ..., and the
 *        heli3dof_f32_ forms) <calls> times, cycling over the K-row input table
 *        of comparison_tables.h (random valid rows, written by studies/bench/comparison.py).
 * Each generated function is its own translation unit (no LTO, nothing inlined). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "comparison_tables.h" /* BENCH_K, X, REF, P9, PD (10), PI (11), XI, Z */
#include "heli3dof.h"
#include "heli3dof_f32.h"

static float XF[BENCH_K][6], REFF[BENCH_K][10], P9F[BENCH_K][9], PDF[BENCH_K][10],
    PIF[BENCH_K][11], XIF[BENCH_K][2], ZF[BENCH_K][2];
volatile double bench_sink; /* keeps the results alive */

#define TO_FLOAT(dst, src, n) do { int i_; for (i_ = 0; i_ < (n); ++i_) (dst)[i_] = (float)(src)[i_]; } while (0)

static double call(int m, int k)
{
    double u[2] = {0}, s[2] = {0};
    float uf[2] = {0}, sf[2] = {0};
    int st = 0;
    switch (m) {
    case 0: st = heli3dof_controller(X[k], REF[k], P9[k], u); break;
    case 1: st = heli3dof_printed_controller(X[k], REF[k], P9[k], u); break;
    case 2: st = heli3dof_dynext_controller(X[k], XI[k], REF[k], PD[k], u, s); break;
    case 3: st = heli3dof_integral_controller(X[k], Z[k], REF[k], PI[k], u, s); break;
    case 4: st = heli3dof_f32_controller(XF[k], REFF[k], P9F[k], uf); break;
    case 5: st = heli3dof_f32_printed_controller(XF[k], REFF[k], P9F[k], uf); break;
    case 6: st = heli3dof_f32_dynext_controller(XF[k], XIF[k], REFF[k], PDF[k], uf, sf); break;
    case 7: st = heli3dof_f32_integral_controller(XF[k], ZF[k], REFF[k], PIF[k], uf, sf); break;
    }
    return st + u[0] + s[0] + uf[0] + sf[0];
}

static const char *const NAMES[] = {
    "heli3dof_controller", "heli3dof_printed_controller", "heli3dof_dynext_controller",
    "heli3dof_integral_controller", "heli3dof_f32_controller", "heli3dof_f32_printed_controller",
    "heli3dof_f32_dynext_controller", "heli3dof_f32_integral_controller"};

int main(int argc, char **argv)
{
    int m, k;
    for (k = 0; k < BENCH_K; ++k) {
        TO_FLOAT(XF[k], X[k], 6); TO_FLOAT(REFF[k], REF[k], 10); TO_FLOAT(P9F[k], P9[k], 9);
        TO_FLOAT(PDF[k], PD[k], 10); TO_FLOAT(PIF[k], PI[k], 11);
        TO_FLOAT(XIF[k], XI[k], 2); TO_FLOAT(ZF[k], Z[k], 2);
    }
    if (argc != 3) {
        fprintf(stderr, "usage: %s <function> <calls>\n", argv[0]);
        return 2;
    }
    for (m = 0; m < (int)(sizeof NAMES / sizeof NAMES[0]); ++m) {
        if (strcmp(argv[1], NAMES[m]) == 0) {
            long c, calls = atol(argv[2]);
            double acc = 0.0;
            for (c = 0; c < calls; ++c) acc += call(m, (int)(c % BENCH_K));
            bench_sink = acc;
            return 0;
        }
    }
    fprintf(stderr, "unknown function %s\n", argv[1]);
    return 2;
}
