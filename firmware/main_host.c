/* Host entry point of the closed loop (double reference, or float under sanitizers). */
#include "loop.h"

int main(void)
{
    return pil_run() == 0 ? 0 : 1;
}
