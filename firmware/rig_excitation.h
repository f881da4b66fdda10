/* The identification flight as a set-point schedule: heli3dof-sim's `excitation` scenario
 * (sim/model/scenarios.py) for the rig loop's set-point input. Travel psib and elevation thb
 * (rad) are each an offset and three sines, periods 30, 11, 4.3 s and 23, 8.7, 3.1 s, faded
 * in from rest over 10 s by the degree-9 smooth step; the rig loop's command generator
 * (reference_update) then smooths them like any set-point. Fly it for 60-90 s, log, and
 * identify (docs/identification.md). */
#ifndef RIG_EXCITATION_H
#define RIG_EXCITATION_H

#include <stdint.h>
#include "rig_loop.h"

/* The excitation's set-point (psib, thb) in rad at tick `tick` (t = tick / RIG_RATE_HZ). */
void rig_excitation_setpoint(uint32_t tick, rig_real sp[2]);

#endif
