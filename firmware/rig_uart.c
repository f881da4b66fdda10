/* The rig loop on the target (QEMU mps2-an386), speaking the line protocol
 * (rig_protocol.h) on UART0 (CMSDK APB UART, 0x40004000; QEMU's -serial stdio): each tick
 * line runs the tick from the SysTick interrupt (rig_timer_lockstep_arm.c), in lockstep
 * with the plant simulated outside (firmware/lockstep.py, firmware/run-uart). "quit" ends
 * the run through semihosting. */
#include <stdint.h>
#include "rig_protocol.h"
#include "rig_timer.h"

#define UART_DATA (*(volatile uint32_t *)0x40004000u)
#define UART_STATE (*(volatile uint32_t *)0x40004004u)
#define UART_CTRL (*(volatile uint32_t *)0x40004008u)
#define UART_BAUDDIV (*(volatile uint32_t *)0x40004010u)
#define TX_FULL 1u
#define RX_FULL 2u

static rig_app app;

static void put(const char *s)
{
    for (; *s != '\0'; ++s) {
        while ((UART_STATE & TX_FULL) != 0u) {
        }
        UART_DATA = (uint32_t)(unsigned char)*s;
    }
}

/* One line (without its newline) into buf; a longer line is cut at n - 1 characters. */
static void get_line(char *buf, unsigned n)
{
    unsigned k = 0u;
    for (;;) {
        while ((UART_STATE & RX_FULL) == 0u) {
        }
        const char c = (char)(UART_DATA & 0xFFu);
        if (c == '\n') {
            break;
        }
        if ((c != '\r') && (k + 1u < n)) {
            buf[k++] = c;
        }
    }
    buf[k] = '\0';
}

static void on_tick(void) { rig_app_tick(&app); }

/* The tick of a line: from the timer interrupt. */
static void in_interrupt(rig_app *a)
{
    (void)a;
    rig_timer_wait();
}

int pil_run(void)
{
    static char line[512], out[256];
    UART_BAUDDIV = 16u;
    UART_CTRL = 3u;            /* TX and RX enable */
    rig_timer_start(on_tick);
    for (;;) {
        get_line(line, sizeof line);
        const rig_line_kind k = rig_app_line(&app, line, out, sizeof out, in_interrupt);
        put(out);
        put("\n");
        if (k == RIG_LINE_QUIT) {
            break;
        }
    }
    rig_timer_stop();
    return 0;
}
