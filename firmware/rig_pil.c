/* Processor-in-the-loop scenario of the rig loop (rig_loop.c): the plant of Eqs. 1-3 in
 * double (heli3dof_plant, RK4 over each 1 ms tick, the voltages held and turned into
 * u by heli3dof_inputs_from_voltages), its angles read as encoder counts
 * round(angle / step) (round half to even, as sim/run/rig_io.py), fed to the loop
 * from the 1 kHz timer (rig_timer.h); the same file on the target (loop in float,
 * plant in software double) and on the host (loop in double with -DRIG_DOUBLE).
 *
 * The lab set: p = heli3dof.LAB_P, the physical set HELI3DOF_LAB_PHYSICAL (+-24 V),
 * heli3dof.estimator_settings(dt=0.001) and heli3dof.reference_settings(dt=0.001)
 * (tests/test_firmware_loop.py checks these constants against the package).
 * Set-point schedule from rest at x = 0: (psib, thb) = (1.0, 0.3) rad for t < 15 s,
 * then (0.0, 0.1) rad to 30 s. At tick RIG_FAULT_TICK the set-point is NaN for one
 * tick (a corrupted command): the loop must hold its voltages and count one fault. At
 * tick RIG_GLITCH_TICK the roll encoder reads RIG_GLITCH_COUNTS for one tick (a corrupted
 * register, -3.3e6 rad): the estimate is implausible, the loop must hold and count it.
 * Output: "REFUSED status" (a p with eps1 = 0, which rig_start must refuse), "START
 * status", every 100 ticks "S t psi theta phi V1 V2 psib_c thb_c", "HOLD k status
 * V1 V2 V1_prev V2_prev" at the fault tick, "GLITCH k status V1 V2 V1_prev V2_prev" at
 * the glitch tick, "STACK bytes" (deepest stack of a tick, from inside the interrupt),
 * "FINAL ticks faults saturations overruns status implausible" (status: the OR over
 * every other tick), then "DONE". */
#include <math.h>
#include <stdio.h>
#include "heli3dof.h"
#include "rig_loop.h"
#include "rig_timer.h"

#ifndef RIG_TICKS
#define RIG_TICKS 30000
#endif
#define RIG_FAULT_TICK 20000L
#define RIG_GLITCH_TICK 25000L
#define RIG_GLITCH_COUNTS (-2147483647L)
#define SAMPLE_EVERY 100
#define PAINT 0xA5A5A5A5u
#define PROBE_WORDS 1024

static const double DT = 1e-3;
static const double P_LAB[9] = {0.007217058501913614, 0.5272083870967741, 0.2,
                                1.0000000000000002, 2.0, 1.0, 4.0, 6.0, 4.0};
static const double PHYS_LAB[9] = HELI3DOF_LAB_PHYSICAL;
static const double QE[5] = {0.001, 2.0, 2.0, 2.0, 0.9};
static const double QR[7] = {0.001, 0.2, 0.5, 0.5, 0.3, -0.4799655442984406,
                             0.4799655442984406};
static const double COUNTS[3] = {RIG_COUNTS_PSI, RIG_COUNTS_THETA, RIG_COUNTS_PHI};

static rig_loop loop;
static volatile int32_t enc[3];          /* the encoder registers */
static volatile rig_real v_out[2];       /* the amplifier inputs */
static volatile rig_real setpoint[2];
static volatile int tick_status;
static volatile unsigned stack_max;
static long tick_index;

__attribute__((noinline)) void rig_mark(void) { __asm volatile("" ::: "memory"); }

static void read_encoders(const double x[6])
{
    for (int i = 0; i < 3; ++i)
        enc[i] = (int32_t)nearbyint(x[2 * i] * COUNTS[i] / 6.283185307179586);
}

/* The timer interrupt's work: counts in, voltages out. Every 1000th tick the stack
   below the handler is painted first and the deepest word the tick wrote is found. */
static void on_tick(void)
{
    const int32_t c[3] = {enc[0], enc[1], enc[2]};
    const rig_real sp[2] = {setpoint[0], setpoint[1]};
    rig_real V[2];
    volatile uint32_t *sp_now = 0;
    const int probe = (tick_index % 1000) == 0;
#ifndef RIG_DOUBLE
    __asm volatile("mov %0, sp" : "=r"(sp_now));
    if (probe)
        for (int i = 1; i <= PROBE_WORDS; ++i)
            sp_now[-i] = PAINT;
#endif
    rig_mark();
    tick_status = rig_tick(&loop, c, sp, V);
    rig_mark();
    v_out[0] = V[0];
    v_out[1] = V[1];
    if (probe && sp_now) {
        unsigned used = PROBE_WORDS;
        while (used > 0 && sp_now[-(int)used] == PAINT)
            --used;
        if (4u * used > stack_max)
            stack_max = 4u * used;
    }
}

static void rk4_step(double x[6], const double u[2])
{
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

static int start(const double x[6])
{
    rig_real p[9], phys[9], qe[5], qr[7];
    int32_t c[3];
    for (int i = 0; i < 9; ++i) {
        p[i] = (rig_real)P_LAB[i];
        phys[i] = (rig_real)PHYS_LAB[i];
    }
    for (int i = 0; i < 5; ++i)
        qe[i] = (rig_real)QE[i];
    for (int i = 0; i < 7; ++i)
        qr[i] = (rig_real)QR[i];
    read_encoders(x);
    for (int i = 0; i < 3; ++i)
        c[i] = enc[i];
    p[2] = (rig_real)0.0;                /* eps1 = 0: must be refused */
    printf("REFUSED %d\n", rig_start(&loop, p, phys, qe, qr, c));
    p[2] = (rig_real)P_LAB[2];
    const int st = rig_start(&loop, p, phys, qe, qr, c);
    printf("START %d\n", st);
    v_out[0] = loop.V[0];
    v_out[1] = loop.V[1];
    return st;
}

int pil_run(void)
{
    double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, u[2], V[2];
    int status = 0;
    printf("RIG heli3dof %s dt=%g ticks=%d\n", sizeof(rig_real) == 4 ? "float" : "double",
           DT, RIG_TICKS);
    if (start(x) != 0)
        return 1;
    rig_timer_start(on_tick);
    for (tick_index = 0; tick_index < RIG_TICKS; ++tick_index) {
        const double t = (double)tick_index * DT;
        const rig_real prev[2] = {v_out[0], v_out[1]};
        setpoint[0] = (rig_real)(t < 15.0 ? 1.0 : 0.0);
        setpoint[1] = (rig_real)(t < 15.0 ? 0.3 : 0.1);
        if (tick_index == RIG_FAULT_TICK)
            setpoint[0] = (rig_real)NAN;
        read_encoders(x);
        if (tick_index == RIG_GLITCH_TICK)
            enc[2] = (int32_t)RIG_GLITCH_COUNTS;
        rig_timer_wait();                /* the tick runs from the timer interrupt */
        if (tick_index == RIG_FAULT_TICK || tick_index == RIG_GLITCH_TICK)
            printf("%s %ld %d %.9e %.9e %.9e %.9e\n",
                   tick_index == RIG_FAULT_TICK ? "HOLD" : "GLITCH", tick_index, tick_status,
                   (double)v_out[0], (double)v_out[1], (double)prev[0], (double)prev[1]);
        else
            status |= tick_status;
        if (tick_index % SAMPLE_EVERY == 0)
            printf("S %.3f %.9e %.9e %.9e %.9e %.9e %.9e %.9e\n", t, x[0], x[2], x[4],
                   (double)v_out[0], (double)v_out[1], (double)loop.ref[0], (double)loop.ref[5]);
        V[0] = (double)v_out[0];
        V[1] = (double)v_out[1];
        (void)heli3dof_inputs_from_voltages(V, PHYS_LAB, u);
        rk4_step(x, u);                  /* the plant over the tick, voltages held */
    }
    rig_timer_stop();
    printf("STACK %u\n", stack_max);
    printf("FINAL %lu %lu %lu %lu %d %lu\n", (unsigned long)loop.ticks,
           (unsigned long)loop.faults, (unsigned long)loop.saturations,
           (unsigned long)rig_timer_overruns(), status, (unsigned long)loop.implausible);
    printf("DONE\n");
    fflush(stdout);
    return rig_timer_overruns() == 0 && loop.faults == 2 && loop.implausible == 1 ? 0 : 1;
}
