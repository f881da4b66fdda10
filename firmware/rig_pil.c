/* The rig loop closed on the target alone, for its cost figures (firmware/rig_bench.py):
 * the plant of Eqs. 1-3 in software double (heli3dof_plant, RK4 over each tick, the
 * voltages held and turned into u by heli3dof_inputs_from_voltages), its angles read as
 * 16-bit counter registers, the loop (float) from the free-running 1 kHz SysTick
 * (rig_timer_arm.c), the settings of rig_params.h, the set-point (1.0, 0.3) rad from rest.
 * The fault scenarios and the comparison with the host run through the line protocol
 * instead (firmware/lockstep.py). Output: "STACK bytes" (deepest stack of a tick, from
 * inside the interrupt), "FINAL ticks holds overruns", "DONE". */
#include <math.h>
#include <stdio.h>
#include "heli3dof.h"
#include "rig_loop.h"
#include "rig_params.h"
#include "rig_timer.h"

#ifndef RIG_TICKS
#define RIG_TICKS 40
#endif
#define PAINT 0xA5A5A5A5u
#define PROBE_WORDS 1024

static const double DT = 1e-3;
static const double PHYS_LAB[9] = HELI3DOF_LAB_PHYSICAL;
static const double COUNTS[3] = {RIG_COUNTS_PSI, RIG_COUNTS_THETA, RIG_COUNTS_PHI};
static const rig_real P[RIG_NP] = RIG_P_INIT;
static const rig_real PHYS[9] = RIG_PHYS_INIT;
static const rig_real QE[RIG_NQE] = RIG_QE_INIT;
static const rig_real QR[RIG_NQR] = RIG_QR_INIT;

static rig_loop loop;
static volatile uint32_t enc[3];         /* the encoder registers */
static volatile rig_real v_out[2];       /* the amplifier inputs */
static volatile unsigned stack_max;
static long tick_index;

__attribute__((noinline)) void rig_mark(void) { __asm volatile("" ::: "memory"); }

static void read_encoders(const double x[6])
{
    for (int i = 0; i < 3; ++i)
        enc[i] = (uint32_t)(int32_t)nearbyint(x[2 * i] * COUNTS[i] / 6.283185307179586) & 0xFFFFu;
}

/* The timer interrupt's work: counts in, voltages out. Every 1000th tick the stack
   below the handler is painted first and the deepest word the tick wrote is found. */
static void on_tick(void)
{
    const uint32_t c[3] = {enc[0], enc[1], enc[2]};
    const rig_real sp[2] = {1.0f, 0.3f};
    rig_real V[2];
    volatile uint32_t *sp_now = 0;
    const int probe = (tick_index % 1000) == 0;
    __asm volatile("mov %0, sp" : "=r"(sp_now));
    if (probe)
        for (int i = 1; i <= PROBE_WORDS; ++i)
            sp_now[-i] = PAINT;
    rig_mark();
    (void)rig_tick(&loop, c, sp, V);
    rig_mark();
    v_out[0] = V[0];
    v_out[1] = V[1];
    if (probe) {
        unsigned used = PROBE_WORDS;
        while (used > 0 && sp_now[-(int)used] == PAINT)
            --used;
        if (4u * used > stack_max)
            stack_max = 4u * used;
    }
}

static void rk4_step(double x[6], const double u[2])
{
    static const double P_LAB[9] = RIG_P_INIT;
    double k[4][6], xs[6];
    static const double c[3] = {0.5, 0.5, 1.0};
    (void)heli3dof_plant(x, u, P_LAB, k[0]);
    for (int s = 0; s < 3; ++s) {
        for (int i = 0; i < 6; ++i)
            xs[i] = x[i] + c[s] * DT * k[s][i];
        (void)heli3dof_plant(xs, u, P_LAB, k[s + 1]);
    }
    for (int i = 0; i < 6; ++i)
        x[i] += DT / 6.0 * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
}

int pil_run(void)
{
    double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, u[2], V[2];
    uint32_t c[3];
    read_encoders(x);
    for (int i = 0; i < 3; ++i)
        c[i] = enc[i];
    if (rig_start(&loop, P, PHYS, QE, QR, c) != 0u)
        return 1;
    v_out[0] = loop.V[0];
    v_out[1] = loop.V[1];
    rig_timer_start(on_tick);
    for (tick_index = 0; tick_index < RIG_TICKS; ++tick_index) {
        read_encoders(x);
        rig_timer_wait();                /* the tick runs from the timer interrupt */
        V[0] = (double)v_out[0];
        V[1] = (double)v_out[1];
        (void)heli3dof_inputs_from_voltages(V, PHYS_LAB, u);
        rk4_step(x, u);                  /* the plant over the tick, voltages held */
    }
    rig_timer_stop();
    printf("STACK %u\n", stack_max);
    printf("FINAL %lu %lu %lu\n", (unsigned long)loop.ticks, (unsigned long)loop.holds,
           (unsigned long)rig_timer_overruns());
    printf("DONE\n");
    fflush(stdout);
    return rig_timer_overruns() == 0 && loop.holds == 0 ? 0 : 1;
}
