/*
 * board.h - the little the example needs from its board: a line of text
 * out (a UART on a device), a stack high-water mark, and an exit.
 *
 * board_cortex_m.c implements it for Cortex-M (semihosting; under
 * qemu-arm user mode with -DBOARD_QEMU_USER), board_host.c with stdio.
 */
#ifndef BOARD_H
#define BOARD_H

#include <stddef.h>
#include <stdint.h>

/* Write a NUL-terminated string. */
void board_puts(const char *s);

/* Fill the unused stack below the caller with a pattern ... */
void board_stack_paint(void);
/* ... and later return how many bytes below that point were used. */
size_t board_stack_used(void);

/* Text helpers on top of board_puts (no printf on the device). */
void board_put_u32(uint32_t v);
void board_put_hex(uint32_t v);

#endif
