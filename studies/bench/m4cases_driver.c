/* Cortex-M4F per-call driver of the worst-case count (studies/bench/m4worst.py), run under QEMU
 * mps2-an386 with one instruction per translation block and every executed block logged.
 *
 * m4cases_table.h (written by m4worst.py) holds M4_NCASES calls: the function of each
 * (M4_FN_*) and up to five input arguments of up to eleven floats. Each call runs between
 * two bench_mark() calls; m4worst.py counts what executes between them outside this file's
 * dispatch (m4_call): the function and everything it calls (sinf, cosf). The statuses are
 * printed after the last call as one line "STATUS s0 s1 ..." in hexadecimal, built without
 * printf so that the trace stays small. Links with firmware/startup.c. */
#include <math.h>
#include <stdio.h>
#include "heli3dof_f32.h"
#include "m4cases_table.h"

static unsigned char STATUS[M4_NCASES];
static char LINE[8 + 3 * M4_NCASES + 2];

__attribute__((noinline)) void bench_mark(void) { __asm volatile("" ::: "memory"); }

__attribute__((noinline)) static int m4_call(int fn, const float (*a)[M4_WIDTH])
{
    float o[2][M4_WIDTH];
    switch (fn) {
    case M4_FN_controller: return heli3dof_f32_controller(a[0], a[1], a[2], o[0]);
    case M4_FN_dynext_controller:
        return heli3dof_f32_dynext_controller(a[0], a[1], a[2], a[3], o[0], o[1]);
    case M4_FN_integral_controller:
        return heli3dof_f32_integral_controller(a[0], a[1], a[2], a[3], o[0], o[1]);
    case M4_FN_integral_antiwindup:
        return heli3dof_f32_integral_antiwindup(a[0], a[1], a[2], a[3], a[4], o[0]);
    case M4_FN_estimator_update:
        return heli3dof_f32_estimator_update(a[0], a[1], a[2], a[3], a[4], o[0], o[1]);
    case M4_FN_differentiator_update:
        return heli3dof_f32_differentiator_update(a[0], a[1], a[2], a[3], a[4], o[0], o[1]);
    case M4_FN_reference_update: return heli3dof_f32_reference_update(a[0], a[1], a[2], o[0]);
    case M4_FN_voltages: return heli3dof_f32_voltages(a[0], a[1], o[0]);
    case M4_FN_thrusts: return heli3dof_f32_thrusts(a[0], a[1], o[0]);
    case M4_FN_plant: return heli3dof_f32_plant(a[0], a[1], a[2], o[0]);
    default: return -1;
    }
}

/* firmware/startup.c (the project's start-up: FPU, data, bss, semihosting) calls these. */
void stack_probe_report(void) { }

int pil_run(void)
{
    static const char HEX[] = "0123456789abcdef";
    int k, n = 0;
    for (k = 0; k < M4_NCASES; ++k) {
        bench_mark();
        const int st = m4_call(M4_FN[k], M4_ARGS[k]);
        bench_mark();
        STATUS[k] = (unsigned char)st;
    }
    for (k = 0; "STATUS"[k]; ++k)
        LINE[n++] = "STATUS"[k];
    for (k = 0; k < M4_NCASES; ++k) {
        LINE[n++] = ' ';
        LINE[n++] = HEX[STATUS[k] >> 4];
        LINE[n++] = HEX[STATUS[k] & 15u];
    }
    LINE[n] = '\0';
    puts(LINE);
    return 0;
}
