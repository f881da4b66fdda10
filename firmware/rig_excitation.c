/* The excitation set-point schedule (rig_excitation.h). Each sine's phase is taken from the
 * tick modulo its period in ticks, so it stays exact in float however long the flight:
 * the periods are whole tenths of a second and RIG_RATE_HZ a multiple of 10. */
#include "rig_excitation.h"

#include <math.h>

#if (RIG_RATE_HZ % 10) != 0
#error "rig_excitation.c: RIG_RATE_HZ must be a multiple of 10 (the periods are tenths of a second)"
#endif

#define EXC_TERMS 3U
#define EXC_RAMP_TICKS (10U * (uint32_t)RIG_RATE_HZ)   /* the fade-in: 10 s */
#define EXC_TWO_PI RIG_REAL(6.28318530717958647692)

/* The degree-9 smooth step r(s) = 126 s^5 - 420 s^6 + 540 s^7 - 315 s^8 + 70 s^9, for
 * s <= 1/2 (its terms then cancel little in float). */
static rig_real exc_smooth_half(rig_real s)
{
    const rig_real s2 = s * s;
    const rig_real poly = RIG_REAL(126.0) + (s * (RIG_REAL(-420.0) + (s * (RIG_REAL(540.0)
        + (s * (RIG_REAL(-315.0) + (s * RIG_REAL(70.0))))))));
    return ((s2 * s2) * s) * poly;
}

/* The fade-in from 0 to 1 (its derivatives 1..4 vanish at both ends), by the symmetry
 * r(s) = 1 - r(1 - s) above s = 1/2. */
static rig_real exc_fade(uint32_t tick)
{
    const uint32_t ramp_ticks = EXC_RAMP_TICKS;
    const rig_real ramp = (rig_real)ramp_ticks;
    rig_real e = RIG_REAL(1.0);
    if (tick < ramp_ticks) {
        if (tick <= (ramp_ticks / 2U)) {
            e = exc_smooth_half((rig_real)tick / ramp);
        } else {
            const uint32_t left = ramp_ticks - tick;
            e = RIG_REAL(1.0) - exc_smooth_half((rig_real)left / ramp);
        }
    }
    return e;
}

void rig_excitation_setpoint(uint32_t tick, rig_real sp[2])
{
    /* Per axis (psib, thb): offset (rad), amplitudes (rad), periods (tenths of a second). */
    static const rig_real offset[2] = {RIG_REAL(0.0), RIG_REAL(0.3)};
    static const rig_real amplitude[2][EXC_TERMS] = {
        {RIG_REAL(1.2), RIG_REAL(0.3), RIG_REAL(0.05)},
        {RIG_REAL(0.25), RIG_REAL(0.08), RIG_REAL(0.02)}};
    static const uint32_t period_ds[2][EXC_TERMS] = {{300U, 110U, 43U}, {230U, 87U, 31U}};
    const uint32_t ticks_per_ds = (uint32_t)RIG_RATE_HZ / 10U;
    const rig_real e = exc_fade(tick);
    uint32_t axis;
    for (axis = 0U; axis < 2U; ++axis) {
        rig_real v = offset[axis];
        uint32_t k;
        for (k = 0U; k < EXC_TERMS; ++k) {
            const uint32_t n = period_ds[axis][k] * ticks_per_ds;
            const uint32_t in_period = tick % n;
            const rig_real phase = EXC_TWO_PI * ((rig_real)in_period / (rig_real)n);
#ifdef RIG_DOUBLE
            v += amplitude[axis][k] * sin(phase);
#else
            v += amplitude[axis][k] * sinf(phase);
#endif
        }
        sp[axis] = v * e;
    }
}
