/* Unit checks of the rig loop's fault state where the line protocol cannot reach it: the
 * overrun run that starts the ramp, the watchdog hook, re-arming, the encoder extension
 * at a 32-bit and a 16-bit wrap, the plausibility of each entry of the estimate. `make -C firmware rig-unit` builds it with a 32-bit travel
 * counter and RIG_WATCHDOG_KICK counting the kicks here; tests/test_firmware_loop.py runs it. Prints "rig-unit: ok" or one line per
 * failed check; exit status 0 or 1. */
#include <stdio.h>
#include "rig_loop.h"
#include "rig_params.h"


unsigned long rig_unit_kicks;

static const rig_real P[RIG_NP] = RIG_P_INIT;
static const rig_real PHYS[9] = RIG_PHYS_INIT;
static const rig_real QE[RIG_NQE] = RIG_QE_INIT;
static const rig_real QR[RIG_NQR] = RIG_QR_INIT;
static int failures;

static void check(int ok, const char *what)
{
    if (!ok) {
        printf("rig-unit FAIL %s\n", what);
        failures++;
    }
}

static uint32_t tick(rig_loop *loop, rig_real V[2])
{
    static const uint32_t raw[3] = {30000u, 30000u, 30000u};
    static const rig_real sp[2] = {RIG_REAL(0.0), RIG_REAL(0.0)};
    return rig_tick(loop, raw, sp, V);
}

static void overruns(void)
{
    static rig_loop loop;
    static const uint32_t raw[3] = {30000u, 30000u, 30000u};
    rig_real V[2];
    check(rig_start(&loop, P, PHYS, QE, QR, raw) == 0u, "a good start");
    check(rig_rearm(&loop, raw) == RIG_E_START && loop.state == RIG_RUN,
          "rearm refused while running");
    rig_unit_kicks = 0u;
    int flagged = 1;
    for (int k = 0; k < 10; ++k) {
        const uint32_t st = tick(&loop, V);
        flagged = flagged && (((st & RIG_E_OVERRUN) != 0u) == ((k % 3) == 2));
        rig_overrun(&loop, (k % 3) == 1);        /* single overruns: no ramp */
    }
    check(flagged, "the tick after an overrun reports RIG_E_OVERRUN, the others not");
    check(loop.state == RIG_RUN && loop.overruns == 3u, "isolated overruns counted, no ramp");
    check(rig_unit_kicks == 10u, "the watchdog kicked once a good tick");
    for (int k = 0; k < RIG_OVERRUN_MAX - 1; ++k) {
        (void)tick(&loop, V);
        rig_overrun(&loop, 1);
    }
    check(loop.state == RIG_RUN, "fewer than RIG_OVERRUN_MAX overruns in a row: no ramp");
    const rig_real V0[2] = {loop.V[0], loop.V[1]};
    (void)tick(&loop, V);
    rig_overrun(&loop, 1);
    check(loop.state == RIG_RAMP, "RIG_OVERRUN_MAX overruns in a row start the ramp");
    rig_unit_kicks = 0u;
    for (int k = 1; k < RIG_RAMP_TICKS; ++k) {
        (void)tick(&loop, V);
    }
    check(loop.state == RIG_RAMP && V[0] > 0.0f && V[0] < V0[0] * 0.01f, "ramping down");
    check(tick(&loop, V) == RIG_E_TRIPPED && V[0] == 0.0f && V[1] == 0.0f,
          "TRIPPED with V = 0 after RIG_RAMP_TICKS");
    check(rig_unit_kicks == 0u, "no watchdog kick while ramping or tripped");
    check(rig_rearm(&loop, raw) == 0u && loop.state == RIG_RUN, "re-armed");
    check((tick(&loop, V) & RIG_E_TRIPPED) == 0u && V[0] > 0.0f, "flying after the re-arm");
    static const uint32_t jumped[3] = {30000u, 31000u, 30000u};   /* 1000 counts in a tick */
    static const rig_real sp[2] = {RIG_REAL(0.0), RIG_REAL(0.0)};
    rig_unit_kicks = 0u;
    check(rig_tick(&loop, jumped, sp, V) == RIG_E_MEASUREMENT && loop.state == RIG_HOLD,
          "a jumped reading rejected: HOLD");
    check(rig_unit_kicks == 0u, "no watchdog kick on a held tick");
    (void)tick(&loop, V);
    check(loop.state == RIG_RUN && rig_unit_kicks == 1u, "RUN again on a good reading, kicked");
}

static void bad_start(void)
{
    static rig_loop loop;
    static const uint32_t big[3] = {0u, 0u, 0x10000u};        /* beyond 16 bits */
    static const uint32_t good[3] = {0u, 0u, 0u};
    rig_real p[RIG_NP], V[2] = {RIG_REAL(1.0), RIG_REAL(1.0)};
    check((rig_start(&loop, P, PHYS, QE, QR, big) & RIG_E_START) != 0u
          && loop.state == RIG_TRIPPED, "a raw value beyond its width refused");
    check(tick(&loop, V) == RIG_E_TRIPPED && V[0] == 0.0f, "a refused start stays at V = 0");
    for (int i = 0; i < RIG_NP; ++i) {
        p[i] = P[i];
    }
    p[3] = -p[3];                                   /* k1 < 0: params_check fails */
    check(rig_start(&loop, p, PHYS, QE, QR, good) != 0u && loop.state == RIG_TRIPPED,
          "bad parameters refused");
}

/* An estimator state that has left the plausible range in one entry (the readings stay
 * good): the tick is held with RIG_E_IMPLAUSIBLE, whichever angle or rate it is. The
 * limits are rig_config.h's defaults (travel 50, elevation 1.2, roll 1.4 rad; rates 1e6). */
static void implausible(void)
{
    static const uint32_t raw[3] = {30000u, 30000u, 30000u};
    static const rig_real sp[2] = {RIG_REAL(0.0), RIG_REAL(0.0)};
    static const struct { int entry; double value; const char *what; } bad[] = {
        {0, 60.0, "travel 60 rad"}, {2, 1.5, "elevation 1.5 rad"}, {4, 1.6, "roll 1.6 rad"},
        {1, 1e8, "travel rate 1e8"}, {3, 1e8, "elevation rate 1e8"}, {5, 1e8, "roll rate 1e8"}};
    char what[96];
    for (unsigned i = 0u; i < sizeof bad / sizeof bad[0]; ++i) {
        static rig_loop loop;
        rig_real V[2];
        check(rig_start(&loop, P, PHYS, QE, QR, raw) == 0u, "a good start");
        loop.s[bad[i].entry] = (rig_real)bad[i].value;
        const uint32_t st = rig_tick(&loop, raw, sp, V);
        snprintf(what, sizeof what, "an estimate with %s is implausible: HOLD", bad[i].what);
        check((st & RIG_E_IMPLAUSIBLE) != 0u && loop.state == RIG_HOLD, what);
    }
}

static void extension(void)
{
    rig_encoder enc;
    const uint32_t start[3] = {0xFFFFFFF0u, 0u, 0u};
    const uint32_t later[3] = {0x10u, 0xFFF0u, 0u};
    int32_t c[3];
    rig_encoder_zero(&enc, start);
    rig_encoder_extend(&enc, later, c);
    check(c[0] == 32 && c[1] == -16 && c[2] == 0,
          "counts extended across the wrap by their difference (32-bit travel, 16-bit elevation)");
}

int main(void)
{
    check(RIG_NO_COMMAND == HELI3DOF_NO_COMMAND && RIG_THRUST_LIMIT == HELI3DOF_E_THRUST_LIMIT,
          "the loop's names of the generated statuses are the header's");
    overruns();
    bad_start();
    implausible();
    extension();
    printf(failures == 0 ? "rig-unit: ok\n" : "rig-unit: %d failure(s)\n", failures);
    return failures == 0 ? 0 : 1;
}
