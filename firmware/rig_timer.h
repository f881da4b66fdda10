/* The 1 kHz timer that drives rig_tick: SysTick on the target (rig_timer_arm.c),
 * a direct call on the host (rig_timer_host.c). The plant simulation of rig_pil.c
 * runs between ticks, in lockstep: the timer runs the tick function only once the
 * simulation waits for it (rig_timer_wait); a tick period that ends while the
 * simulation still runs is counted as an overrun and skipped. */
#ifndef RIG_TIMER_H
#define RIG_TIMER_H

#include <stdint.h>

typedef void (*rig_tick_fn)(void);

void rig_timer_start(rig_tick_fn fn);   /* fn runs every 1 ms from now on */
void rig_timer_wait(void);              /* returns once fn has run once more */
void rig_timer_stop(void);
uint32_t rig_timer_overruns(void);

#endif
