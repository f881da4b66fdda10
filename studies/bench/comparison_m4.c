/* Cortex-M4F instruction-count driver of the compared laws (studies/bench/comparison.py, counted
 * by studies/bench/m4count.py under QEMU like studies/bench/m4_driver.c).
 *
 * bench_mark() splits the run into four phases, one per float law (controller, printed
 * controller, dynamic extension, integral law), each called once per row of the
 * BENCH_K-row table of comparison_tables.h (rounded to float before the first mark).
 * All loop code is in bench_run, which studies/bench/m4count.py does not count. Links with
 * firmware/startup.c, which calls pil_run() and exits through semihosting. */
#include "comparison_tables.h"
#include "heli3dof_f32.h"

static float XF[BENCH_K][6], REFF[BENCH_K][10], P9F[BENCH_K][9], PDF[BENCH_K][10],
    PIF[BENCH_K][11], XIF[BENCH_K][2], ZF[BENCH_K][2];
volatile float bench_sink;

__attribute__((noinline)) void bench_mark(void) { __asm volatile("" ::: "memory"); }

__attribute__((noinline)) static void bench_run(int m)
{
    int k;
    float u[2] = {0}, s[2] = {0}, acc = 0.0f;
    bench_mark();
    for (k = 0; k < BENCH_K; ++k) {
        int st = 0;
        switch (m) {
        case 0: st = heli3dof_f32_controller(XF[k], REFF[k], P9F[k], u); break;
        case 1: st = heli3dof_f32_printed_controller(XF[k], REFF[k], P9F[k], u); break;
        case 2: st = heli3dof_f32_dynext_controller(XF[k], XIF[k], REFF[k], PDF[k], u, s); break;
        default: st = heli3dof_f32_integral_controller(XF[k], ZF[k], REFF[k], PIF[k], u, s); break;
        }
        acc += (float)st + u[0] + s[0];
    }
    bench_sink = acc;
}

static void to_float(float *dst, const double *src, int n)
{
    int i;
    for (i = 0; i < n; ++i) dst[i] = (float)src[i];
}

/* firmware/startup.c (the project's start-up: FPU, data, bss, semihosting) calls these. */
void stack_probe_report(void) { }

int pil_run(void)
{
    int k, m;
    for (k = 0; k < BENCH_K; ++k) {
        to_float(XF[k], X[k], 6); to_float(REFF[k], REF[k], 10); to_float(P9F[k], P9[k], 9);
        to_float(PDF[k], PD[k], 10); to_float(PIF[k], PI[k], 11);
        to_float(XIF[k], XI[k], 2); to_float(ZF[k], Z[k], 2);
    }
    for (m = 0; m < 4; ++m) bench_run(m);
    bench_mark();
    return 0;
}
