/*
 * board_common.h - number formatting and the stack painting shared by the
 * board files (included by them, once).
 */
#include "board.h"

#define BOARD_PAINT 0xA5C3E1F7u

void board_put_u32(uint32_t v)
{
    char b[11];
    int i = 10;
    b[i] = 0;
    do {
        b[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    board_puts(b + i);
}

void board_put_hex(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    char b[11];
    int i;
    b[0] = '0';
    b[1] = 'x';
    for (i = 0; i < 8; i++)
        b[2 + i] = digits[(v >> (28 - 4 * i)) & 15u];
    b[10] = 0;
    board_puts(b);
}

/* The painted region: from `gap` bytes below ref (ref is about the
 * caller's stack pointer; the gap keeps clear of the painter's own frame
 * and of x86-64's red zone) down to BOARD_PAINT_BYTES below ref. */
static volatile uint32_t *paint_ref;

static void paint_below(uintptr_t ref, size_t gap)
{
    volatile uint32_t *top = (volatile uint32_t *)((ref - gap) & ~(uintptr_t)3);
    volatile uint32_t *p = (volatile uint32_t *)((ref - BOARD_PAINT_BYTES) & ~(uintptr_t)3);
    paint_ref = (volatile uint32_t *)(ref & ~(uintptr_t)3);
    while (p < top)
        *p++ = BOARD_PAINT;
}

/* Bytes between ref and the lowest word no longer holding the pattern. */
size_t board_stack_used(void)
{
    volatile uint32_t *p = paint_ref - BOARD_PAINT_BYTES / 4;
    while (p < paint_ref && *p == BOARD_PAINT)
        p++;
    return (size_t)(paint_ref - p) * 4u;
}
