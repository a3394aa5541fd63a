/*
 * board_host.c - the example's board on a desktop: stdout, and a stack
 * high-water mark painted below the caller's frame.
 */
#include <stdio.h>

#define BOARD_PAINT_BYTES 65536u
#include "board_common.h"

void board_puts(const char *s)
{
    fputs(s, stdout);
}

__attribute__((noinline)) void board_stack_paint(void)
{
    /* This frame is about the caller's stack pointer; paint from 512
     * bytes under it, clear of this frame and of the red zone. */
    paint_below((uintptr_t)__builtin_frame_address(0), 512u);
}
