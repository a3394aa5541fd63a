/*
 * embedded_view.c - how a device embeds the ptlf runtime: a light field in
 * flash shown on a 160x128 RGB565 display, turning around the object.
 *
 *  - every buffer is static: the decoder, the renderer, their workspaces
 *    and one 8-row strip of pixels; no heap, no floating point;
 *  - the container is a const array (lightfield.c, generated at build time
 *    from a .ptlf file), so the linker keeps it in flash and the runtime
 *    uses its raw planes in place (execute in place): in_place_only = 1,
 *    so no plane is copied into RAM;
 *  - each strip goes to the display as soon as it is rendered; here the
 *    "display" is a stub that checksums what it is sent.
 *
 * Builds for Cortex-M4 and for the host (see README.md); both print the
 * checksum of every frame, which must agree, and the RAM used.
 */
#include "board.h"
#include "lightfield.h"
#include "ptlf.h"

#define DISPLAY_W 160
#define DISPLAY_H 128
#define STRIP_ROWS 8

/* Limits for the files this device accepts: they alone fix the RAM. */
#define MAX_CAMERAS 12
#define MAX_SIZE 32 /* camera images up to 32x32 */
#define MAX_CHUNKS 64
#define IO_BLOCK 512
#define SLOTS 3 /* resident cameras: one camera-sphere triangle */

/* ptlf_render_workspace_size() for the limits above, rounded up; checked
 * at start-up. (Pointers make it larger on a 64-bit host, and builds not
 * for size add 512 bytes a slot of relit-pixel cache.) */
#if PTLF_IMAGE_MODEL /* slots point to their prepared light: 64 more */
#define RENDER_WS_BYTES (sizeof(void *) > 4 ? 5056u : 3392u)
#else
#define RENDER_WS_BYTES (sizeof(void *) > 4 ? 4992u : 3328u)
#endif

static ptlf_decoder decoder;
static ptlf_renderer renderer;
static uint64_t decoder_ws[IO_BLOCK / 8];           /* 8-byte aligned */
static uint64_t render_ws_mem[(RENDER_WS_BYTES + 64u) / 8u]; /* aligned below */
static uint16_t strip[STRIP_ROWS][DISPLAY_W];

#define BACKGROUND 0xF81Fu /* RGB565 of (255, 0, 255) */

/* The display stub: a checksum of every pixel sent, and a count of the
 * pixels that are not background. */
static uint32_t frame_crc, object_pixels;

static void display_strip(uint32_t row0, uint32_t rows, const uint16_t *px)
{
    uint32_t i;
    (void)row0;
    frame_crc = ptlf_crc32c(frame_crc, px, (size_t)rows * DISPLAY_W * 2u);
    for (i = 0; i < rows * DISPLAY_W; i++)
        object_pixels += px[i] != BACKGROUND;
}

/* Eye positions (q16) of a turntable at radius 3.2 and height 0.8 around
 * the object, which sits inside the camera sphere (radius 2). */
static const int32_t eyes[4][3] = {{0, 52429, 209715},
                                   {209715, 52429, 0},
                                   {0, 52429, -209715},
                                   {-209715, 52429, 0}};

static void say(const char *what, ptlf_status s)
{
    board_puts(what);
    board_puts(": ");
    board_puts(ptlf_status_name(s));
    board_puts("\n");
}

static int run(void)
{
    ptlf_limits lim;
    ptlf_view v;
    ptlf_status s;
    size_t need;
    uint8_t *render_ws;
    uint32_t f;

    lim.max_cameras = MAX_CAMERAS;
    lim.max_width = MAX_SIZE;
    lim.max_height = MAX_SIZE;
    lim.max_chunks = MAX_CHUNKS;
    lim.io_block = IO_BLOCK;
    lim.use_zstd = 0;
    if (ptlf_workspace_size(&lim) > sizeof decoder_ws)
        return 1;
    s = ptlf_open_memory(&decoder, lightfield_ptlf, lightfield_ptlf_size, &lim,
                         decoder_ws, sizeof decoder_ws);
    if (s != PTLF_OK) {
        say("open", s);
        return 1;
    }

    /* The render workspace must be 64-byte aligned. */
    render_ws = (uint8_t *)render_ws_mem +
                ((64u - ((uintptr_t)render_ws_mem & 63u)) & 63u);
    need = ptlf_render_workspace_size(&lim, SLOTS, 1);
    if (need == 0 || need > RENDER_WS_BYTES) {
        board_puts("render workspace: ");
        board_put_u32((uint32_t)need);
        board_puts(" bytes needed, more than RENDER_WS_BYTES\n");
        return 1;
    }
    s = ptlf_render_init(&renderer, &decoder, render_ws, need, SLOTS, 1);
    if (s != PTLF_OK) {
        say("render_init", s);
        return 1;
    }

    for (f = 0; f < 4; f++) {
        uint32_t row;
        v.eye_q16[0] = eyes[f][0];
        v.eye_q16[1] = eyes[f][1];
        v.eye_q16[2] = eyes[f][2];
        v.target_q16[0] = v.target_q16[1] = v.target_q16[2] = 0;
        v.up_q16[0] = 0;
        v.up_q16[1] = 65536;
        v.up_q16[2] = 0;
        v.light_q16[0] = eyes[f][0]; /* from above the viewer */
        v.light_q16[1] = eyes[f][1] + 131072;
        v.light_q16[2] = eyes[f][2];
        v.tan_half_fov_q16 = 24000; /* about 40 degrees vertically */
        v.width = DISPLAY_W;
        v.height = DISPLAY_H;
        v.background[0] = 255; /* magenta: BACKGROUND in RGB565 */
        v.background[1] = 0;
        v.background[2] = 255;
        s = ptlf_render_set_view(&renderer, &v);
        if (s != PTLF_OK) {
            say("set_view", s);
            return 1;
        }
        frame_crc = 0;
        object_pixels = 0;
        for (row = 0; row < DISPLAY_H; row += STRIP_ROWS) {
            s = ptlf_render_rows(&renderer, row, STRIP_ROWS, PTLF_RGB565,
                                 strip, sizeof strip[0]);
            if (s != PTLF_OK) {
                say("render_rows", s);
                return 1;
            }
            display_strip(row, STRIP_ROWS, &strip[0][0]);
        }
        board_puts("frame ");
        board_put_u32(f);
        board_puts(": crc ");
        board_put_hex(frame_crc);
        board_puts(", ");
        board_put_u32(object_pixels);
        board_puts(" object pixels\n");
    }
    return 0;
}

int main(int argc, char **argv)
{
    int rc;
    size_t stack;
    uint32_t total;
    size_t need = 0;
    (void)argc;
    (void)argv;
    board_stack_paint();
    rc = run();
    stack = board_stack_used();
    if (rc != 0)
        return rc;
    {
        ptlf_limits lim;
        lim.max_cameras = MAX_CAMERAS;
        lim.max_width = lim.max_height = MAX_SIZE;
        lim.max_chunks = MAX_CHUNKS;
        lim.io_block = IO_BLOCK;
        lim.use_zstd = 0;
        need = ptlf_render_workspace_size(&lim, SLOTS, 1);
    }
    total = (uint32_t)(sizeof decoder + sizeof renderer + sizeof decoder_ws +
                       need + sizeof strip + stack);
    board_puts("RAM: decoder ");
    board_put_u32((uint32_t)sizeof decoder);
    board_puts(" + renderer ");
    board_put_u32((uint32_t)sizeof renderer);
    board_puts(" + decoder workspace ");
    board_put_u32((uint32_t)sizeof decoder_ws);
    board_puts(" + render workspace ");
    board_put_u32((uint32_t)need);
    board_puts(" + strip ");
    board_put_u32((uint32_t)sizeof strip);
    board_puts(" + stack ");
    board_put_u32((uint32_t)stack);
    board_puts(" (measured) = ");
    board_put_u32(total);
    board_puts(" bytes; container ");
    board_put_u32(lightfield_ptlf_size);
    board_puts(" bytes in flash\n");
    return 0;
}
