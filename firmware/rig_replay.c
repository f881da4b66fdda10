/* The rig loop on the host, speaking the line protocol (rig_protocol.h) on standard input
 * and output, one flushed line out per line in: a plant simulated outside drives the
 * loop tick by tick, or a logged run is replayed.
 *
 * Usage: rig_replay            the loop
 *        rig_replay --print-config
 *        rig_replay --print-excitation N   the excitation schedule's set-points at ticks
 *                                          0..N-1, "PSIB THB" a line (rig_excitation.h)
 * Exit status: 0 at "quit" or the end of the input, 2 for a bad argument. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rig_excitation.h"
#include "rig_protocol.h"

static void direct(rig_app *app) { rig_app_tick(app); }

int main(int argc, char **argv)
{
    static rig_app app;
    static char line[512], out[1024];
    if ((argc == 2) && (strcmp(argv[1], "--print-config") == 0)) {
        rig_app_config(out, sizeof out);
        fputs(out, stdout);
        return 0;
    }
    if ((argc == 3) && (strcmp(argv[1], "--print-excitation") == 0)) {
        char *end = NULL;
        const unsigned long n = strtoul(argv[2], &end, 10);
        rig_real sp[2];
        if ((end == argv[2]) || (*end != '\0') || (argv[2][0] == '-') || (n > 0xFFFFFFFFUL)) {
            fprintf(stderr, "rig_replay: --print-excitation needs a tick count, got %s\n",
                    argv[2]);
            return 2;
        }
        for (unsigned long k = 0UL; k < n; ++k) {
            rig_excitation_setpoint((uint32_t)k, sp);
            printf("%.17g %.17g\n", (double)sp[0], (double)sp[1]);
        }
        return 0;
    }
    if (argc != 1) {
        fprintf(stderr, "rig_replay: unknown argument %s (usage: rig_replay [--print-config] "
                "[--print-excitation N])\n", argv[1]);
        return 2;
    }
    while (fgets(line, sizeof line, stdin) != NULL) {
        const rig_line_kind k = rig_app_line(&app, line, out, sizeof out, direct);
        puts(out);
        fflush(stdout);
        if (k == RIG_LINE_QUIT) {
            break;
        }
    }
    return 0;
}
