/* Wrap-safe extension of the raw encoder counters (rig_encoder.h). */
#include "rig_encoder.h"

static const uint32_t WIDTH[3] = {RIG_WIDTH_PSI, RIG_WIDTH_THETA, RIG_WIDTH_PHI};

/* The mask of a width-bit register (width in 1..32). */
static uint32_t mask(uint32_t width)
{
    return 0xFFFFFFFFu >> (32u - width);
}

/* d (a difference modulo 2^width) as a signed number in [-2^(width-1), 2^(width-1)). */
static int32_t signed_delta(uint32_t d, uint32_t width)
{
    const uint32_t m = mask(width);
    const uint32_t half = (m >> 1) + 1u;
    const uint32_t dm = d & m;
    int32_t out;
    if (dm < half) {
        out = (int32_t)dm;
    } else {
        const uint32_t below = m - dm;  /* 2^width - 1 - dm */
        out = -(int32_t)below - 1;      /* dm - 2^width, without overflow */
    }
    return out;
}

int rig_encoder_raw_fits(const uint32_t raw[3])
{
    int ok = 1;
    for (int i = 0; i < 3; ++i) {
        if ((raw[i] & ~mask(WIDTH[i])) != 0u) {
            ok = 0;
        }
    }
    return ok;
}

void rig_encoder_zero(rig_encoder *enc, const uint32_t raw[3])
{
    for (int i = 0; i < 3; ++i) {
        enc->raw[i] = raw[i];
        enc->counts[i] = 0;
    }
}

void rig_encoder_extend(const rig_encoder *enc, const uint32_t raw[3], int32_t counts[3])
{
    for (int i = 0; i < 3; ++i) {
        const int32_t d = signed_delta(raw[i] - enc->raw[i], WIDTH[i]);
        const int64_t c = (int64_t)enc->counts[i] + (int64_t)d;
        /* saturate (far outside every range check) instead of overflowing */
        counts[i] = (c > INT32_MAX) ? INT32_MAX : ((c < INT32_MIN) ? INT32_MIN : (int32_t)c);
    }
}

void rig_encoder_accept(rig_encoder *enc, int i, uint32_t raw, int32_t counts)
{
    enc->raw[i] = raw;
    enc->counts[i] = counts;
}
