/* The encoder layer of the rig loop: raw hardware counter registers -> counts extended
 * past the register's wrap -> angles (rad), zeroed at the start with the elevation at its
 * rest angle. Widths, counts per revolution and directions come from rig_config.h. */
#ifndef RIG_ENCODER_H
#define RIG_ENCODER_H

#include <stdint.h>
#include "rig_config.h"

/* The reading an extension is based on: the last accepted raw value of each axis and
 * its extended count (counts since the start, in the counter's own direction). */
typedef struct {
    uint32_t raw[3];
    int32_t counts[3];
} rig_encoder;

/* 1 when every raw value fits its counter's width, else 0 (a register read wrongly). */
int rig_encoder_raw_fits(const uint32_t raw[3]);

/* Zero the counts at the start: the raw values read now are the rest position. */
void rig_encoder_zero(rig_encoder *enc, const uint32_t raw[3]);

/* The extended counts of a new reading: the base count plus the difference of the raw
 * values modulo 2^width, taken in [-2^(width-1), 2^(width-1)) (wrap-safe as long as an
 * axis moves less than half the register's range between accepted readings). */
void rig_encoder_extend(const rig_encoder *enc, const uint32_t raw[3], int32_t counts[3]);

/* Accept the reading of axis i: it becomes the base of the next extension. */
void rig_encoder_accept(rig_encoder *enc, int i, uint32_t raw, int32_t counts);

#endif
