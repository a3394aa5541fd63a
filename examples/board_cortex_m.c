/*
 * board_cortex_m.c - the example's board on a Cortex-M: text through ARM
 * semihosting (a debugger prints it; a product would write to its UART
 * here), and a stack high-water mark painted below the caller.
 *
 * With -DBOARD_QEMU_USER the same code runs under qemu-arm user mode
 * (`qemu-arm -cpu max prog.elf`, Thumb state on an A-profile core): it has
 * its own _start, and semihosting goes through SVC 0xAB, the call qemu's
 * user mode serves; on an M-profile device it is BKPT 0xAB. Otherwise the
 * C library's start-up (newlib's crt0 with nosys.specs) calls main.
 */
#define BOARD_PAINT_BYTES 8192u
#include "board_common.h"

#define SYS_OPEN 0x01
#define SYS_WRITE0 0x04
#define SYS_WRITE 0x05
#define SYS_EXIT 0x18
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
#ifdef BOARD_QEMU_USER
    __asm__ volatile("svc 0xab" : "+r"(r0) : "r"(r1) : "memory");
#else
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
#endif
    return r0;
}

/* Semihosting's console, ":tt" opened for writing: the debugger's (or
 * qemu's) standard output. */
static int console = -1;

void board_puts(const char *s)
{
    uint32_t block[3];
    size_t n = 0;
    while (s[n])
        n++;
    if (console < 0) {
        block[0] = (uint32_t)(uintptr_t)":tt";
        block[1] = 4; /* mode "w" */
        block[2] = 3;
        console = semihost(SYS_OPEN, block);
    }
    if (console < 0) {
        semihost(SYS_WRITE0, s);
        return;
    }
    block[0] = (uint32_t)console;
    block[1] = (uint32_t)(uintptr_t)s;
    block[2] = (uint32_t)n;
    semihost(SYS_WRITE, block);
}

__attribute__((noinline)) void board_stack_paint(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    paint_below(sp, 64u);
}

#ifdef BOARD_QEMU_USER
int main(int argc, char **argv);
void board_start(uint32_t *sp);
void _start(void);

/* The initial stack holds argc, then argv (as Linux lays it out). */
void board_start(uint32_t *sp)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)main((int)sp[0], (char **)(void *)(sp + 1));
    semihost(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}

__attribute__((naked)) void _start(void)
{
    __asm__ volatile("mov r0, sp\n\tb board_start");
}
#endif
