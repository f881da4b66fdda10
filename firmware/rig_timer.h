/* The 1 kHz timer that drives the rig tick on the emulated target: the free-running
 * SysTick of rig_timer_arm.c (rig_pil.c, its plant simulated between ticks: a tick
 * period that ends while the simulation still runs is counted as an overrun and
 * skipped), or one tick per line of the line protocol (rig_timer_lockstep_arm.c,
 * rig_uart.c). rig_timer_wait returns once the tick function has run once more. A
 * board drives the tick from its own timer (firmware/README.md). */
#ifndef RIG_TIMER_H
#define RIG_TIMER_H

#include <stdint.h>

typedef void (*rig_tick_fn)(void);

void rig_timer_start(rig_tick_fn fn);   /* fn runs every 1 ms from now on */
void rig_timer_wait(void);              /* returns once fn has run once more */
void rig_timer_stop(void);
uint32_t rig_timer_overruns(void);

#endif
