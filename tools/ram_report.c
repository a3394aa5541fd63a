/*
 * ram_report.c - RAM of typical device configurations, from the runtime's
 * own answers: sizeof(ptlf_decoder), sizeof(ptlf_renderer),
 * ptlf_workspace_size() and ptlf_render_workspace_size() for the limits of
 * each configuration, plus its strip buffer and the stack.
 *
 *   ram_report [VIEW_STACK RELIGHT_STACK]
 *
 * The stack figures are the static worst cases of tools/stack_report.sh
 * (`--viewer`): over the entry points a viewer calls, and a relighter.
 * Built for the host and as Cortex-M4 code (run under qemu-arm: the same
 * struct layouts, 32-bit pointers and short enums as on the device), with
 * board.h for output so it needs no printf. The container itself is not
 * counted: it stays in (execute-in-place) flash.
 */
#include "board.h"
#include "ptlf.h"

#define TARGET_RAM 16384u /* issue 6: the tiny viewer configuration */

typedef struct config {
    const char *name;
    uint32_t cameras, size, chunks;
    uint32_t render; /* 1: novel views, 0: relight one camera */
    uint32_t slots, in_place_only, io_block, use_zstd;
    uint32_t strip_w, strip_rows, bpp;
} config;

static const config configs[] = {
    {"view  12 cams 128x128 -> 160x128 RGB565, 8-row strips, XIP", 12, 128,
     52, 1, 3, 1, 512, 0, 160, 8, 2},
    {"view  12 cams 32x32 -> 160x128 RGB565 (examples/)", 12, 32, 64, 1, 3,
     1, 512, 0, 160, 8, 2},
    {"view  42 cams 128x128 -> 320x240 RGB565, 16-row, XIP", 42, 128, 172,
     1, 3, 1, 512, 0, 320, 16, 2},
    {"view  162 cams 64x64 -> 240x240 RGB565, 8-row, XIP", 162, 64, 652, 1,
     4, 1, 512, 0, 240, 8, 2},
    {"view  12 cams 64x64, planes in RAM (3 slots), reader", 12, 64, 52, 1,
     3, 0, 512, 0, 160, 8, 2},
    {"view  12 cams 64x64, planes in RAM, zstd", 12, 64, 52, 1, 3, 0, 4096,
     1, 160, 8, 2},
    {"relit PTM 512x512 -> 8-row RGB565 strips, XIP", 1, 512, 8, 0, 0, 1,
     512, 0, 512, 8, 2},
};
#define NCONFIG (sizeof configs / sizeof configs[0])

static uint32_t parse_u32(const char *s)
{
    uint32_t v = 0;
    while (*s >= '0' && *s <= '9')
        v = v * 10u + (uint32_t)(*s++ - '0');
    return v;
}

/* A number right-aligned in w columns. */
static void col(uint32_t v, int w)
{
    uint32_t t = v;
    int n = 1;
    while (t >= 10u) {
        t /= 10u;
        n++;
    }
    while (n++ < w)
        board_puts(" ");
    board_put_u32(v);
}

static void text(const char *s, int w)
{
    int n = 0;
    while (s[n])
        n++;
    board_puts(s);
    while (n++ < w)
        board_puts(" ");
}

int main(int argc, char **argv)
{
    uint32_t view_stack = argc > 1 ? parse_u32(argv[1]) : 0;
    uint32_t relight_stack = argc > 2 ? parse_u32(argv[2]) : 0;
    uint32_t i;
    int fails = 0;
    board_puts("RAM per configuration, bytes (container not counted; ");
    board_put_u32((uint32_t)(sizeof(void *) * 8u));
    board_puts("-bit pointers; stack: static worst case)\n");
    text("configuration", 58);
    board_puts(" decoder render dec_ws rnd_ws  strip  stack  total\n");
    for (i = 0; i < NCONFIG; i++) {
        const config *c = &configs[i];
        ptlf_limits lim;
        uint32_t dws, rws = 0, strip, stack, total;
        lim.max_cameras = c->cameras;
        lim.max_width = lim.max_height = c->size;
        lim.max_chunks = c->chunks;
        lim.io_block = c->io_block;
        lim.use_zstd = c->use_zstd;
        dws = (uint32_t)ptlf_workspace_size(&lim);
        text(c->name, 58);
        if (dws == 0) {
            board_puts(" (zstd not built in)\n");
            continue;
        }
        if (c->render)
            rws = (uint32_t)ptlf_render_workspace_size(&lim, c->slots,
                                                       c->in_place_only);
        strip = c->strip_w * c->strip_rows * c->bpp;
        stack = c->render ? view_stack : relight_stack;
        total = (uint32_t)sizeof(ptlf_decoder) +
                (c->render ? (uint32_t)sizeof(ptlf_renderer) : 0u) + dws +
                rws + strip + stack;
        col((uint32_t)sizeof(ptlf_decoder), 8);
        col(c->render ? (uint32_t)sizeof(ptlf_renderer) : 0u, 7);
        col(dws, 7);
        col(rws, 7);
        col(strip, 7);
        col(stack, 7);
        col(total, 7);
        board_puts("\n");
        if (i == 0) {
            int ok = total <= TARGET_RAM && stack > 0;
            board_puts(ok ? "check: RAM of the first configuration "
                          : "FAIL: RAM of the first configuration ");
            board_put_u32(total);
            board_puts(ok ? " <= " : " (or no stack figure) above ");
            board_put_u32(TARGET_RAM);
            board_puts(ok ? ": met\n" : "\n");
            fails += !ok;
        }
    }
    return fails ? 1 : 0;
}
