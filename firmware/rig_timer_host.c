/* Host timer of the rig loop: each wait calls the tick function directly. */
#include "rig_timer.h"

static rig_tick_fn tick_fn;

void rig_timer_start(rig_tick_fn fn) { tick_fn = fn; }
void rig_timer_wait(void) { tick_fn(); }
void rig_timer_stop(void) { tick_fn = 0; }
uint32_t rig_timer_overruns(void) { return 0; }
