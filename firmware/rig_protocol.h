/* The rig loop's line protocol (firmware/README.md), shared by the host program
 * (rig_replay.c) and the target's UART build (rig_uart.c). One line in, one line out:
 *
 *   in:  RAW_PSI RAW_THETA RAW_PHI SP_PSIB SP_THB    raw counter registers, set-point (rad)
 *   out: V1 V2 STATE STATUS PSIB_C THB_C             volts (channel order), state, status
 *                                                    bits, the command tracked (rad)
 *
 * The first tick line starts the loop (its raw values are the rest position); a refused
 * start leaves it TRIPPED. "rearm RAW_PSI RAW_THETA RAW_PHI" re-arms a TRIPPED loop and
 * answers like a tick. "quit" answers "FINAL ticks holds rejected implausible
 * bad_setpoints saturations overruns longest_hold" and ends the program. A line it cannot
 * read answers "ERR " and what is wrong, and leaves the loop as it was. */
#ifndef RIG_PROTOCOL_H
#define RIG_PROTOCOL_H

#include <stddef.h>
#include "rig_loop.h"

/* The program's state: the loop, whether it started, and this tick's inputs and outputs
 * (so that the tick itself can run from an interrupt: rig_app_tick). */
typedef struct {
    rig_loop loop;
    int started;
    uint32_t raw[3];
    rig_real setpoint[2];
    rig_real V[2];
    uint32_t status;
} rig_app;

/* What rig_app_line did: answered a tick, answered quit (end), or a line it cannot read. */
typedef enum { RIG_LINE_TICK = 0, RIG_LINE_QUIT = 1, RIG_LINE_ERROR = 2 } rig_line_kind;

/* Runs the tick on app's inputs (the timer interrupt's work). */
void rig_app_tick(rig_app *app);

/* Reads one line, runs it (a tick through run_tick(app), which must call rig_app_tick
 * once), writes the answer (no newline) into out. */
rig_line_kind rig_app_line(rig_app *app, const char *line, char *out, size_t n,
                           void (*run_tick)(rig_app *app));

/* The configuration, one "name value" a line, into out. */
void rig_app_config(char *out, size_t n);

#endif
