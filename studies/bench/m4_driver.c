/* Cortex-M4F instruction-count driver for `python -m bench` (studies/bench/m4count.py), run under
 * QEMU mps2-an386 with one instruction per translation block and every executed block
 * logged (-singlestep -d exec,nochain): deterministic, no timer involved.
 *
 * Four calls of bench_mark() split the run into three phases: the generated float
 * controller, the lean one with every check, then the lean one, each called once per row of the BENCH_K-row table of
 * bench_tables.h (the table of the x86 benchmark, rounded to float before the first mark).
 * studies/bench/m4count.py counts the instructions executed inside each phase outside this file's
 * loop code: the controller and everything it calls (sinf, cosf). It links with
 * firmware/startup.c, which calls pil_run() and exits through semihosting. */
#include "bench_tables.h"
#include "heli3dof_f32.h"
#include "lean_controller.h"

static float XF[BENCH_K][6], REFF[BENCH_K][10], PF[BENCH_K][9];
volatile float bench_sink;

__attribute__((noinline)) void bench_mark(void) { __asm volatile("" ::: "memory"); }

__attribute__((noinline)) static void bench_run(int (*fn)(const float *, const float *,
                                                          const float *, float *))
{
    int k;
    float u[2], acc = 0.0f;
    bench_mark();
    for (k = 0; k < BENCH_K; ++k) acc += (float)fn(XF[k], REFF[k], PF[k], u) + u[0];
    bench_sink = acc;
}

/* firmware/startup.c (the project's start-up: FPU, data, bss, semihosting) calls these. */
void stack_probe_report(void) { }

int pil_run(void)
{
    int k, i;
    for (k = 0; k < BENCH_K; ++k) {
        for (i = 0; i < 6; ++i) XF[k][i] = (float)X[k][i];
        for (i = 0; i < 10; ++i) REFF[k][i] = (float)REF[k][i];
        for (i = 0; i < 9; ++i) PF[k][i] = (float)P[k][i];
    }
    bench_run(heli3dof_f32_controller);
    bench_run(lean_checked_f32_controller);
    bench_run(lean_f32_controller);
    bench_mark();
    return 0;
}
