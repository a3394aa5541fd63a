/*
 * link_main.c - a tiny bare-metal program that references the runtime's
 * public entry points, so that a --gc-sections link shows what a device
 * really carries (runtime code plus whatever libgcc helpers it pulls in).
 *
 *   -DLINK_VIEWER  decode + relight + render as a viewer uses them
 *                  (open in place, camera records, planes, relight, novel
 *                  views): the configuration of examples/embedded_view.c;
 *                  linked against -DPTLF_MODEL=0 objects (paper-only)
 *   -DLINK_MODEL   with -DLINK_VIEWER: the same viewer on PTLF_MODEL=1
 *                  objects, opening and relighting profile 3 too
 *                  (-DPTLF_IMAGE_MODEL=0 objects), or with -DLINK_IMAGE
 *                  profiles 3 and 4 (the default objects: the same calls
 *                  reach spec 1.2 §16's open and relight)
 *   (default)      every public function of ptlf.h
 *
 * Never run: it only has to link. memcpy/memset are provided here, as on a
 * device without a C library, so that nothing but libgcc is linked in.
 */
#include <stddef.h>
#include <stdint.h>

#include "ptlf.h"

void *memcpy(void *d, const void *s, size_t n);
void *memset(void *d, int c, size_t n);

void *memcpy(void *d, const void *s, size_t n)
{
    unsigned char *a = d;
    const unsigned char *b = s;
    while (n--)
        *a++ = *b++;
    return d;
}

void *memset(void *d, int c, size_t n)
{
    unsigned char *a = d;
    while (n--)
        *a++ = (unsigned char)c;
    return d;
}

/* Opaque to the compiler: stands for the device's flash, RAM and I/O. */
extern const uint8_t link_file[];
extern uint8_t link_ram[];
extern volatile uint32_t link_sink;

#ifndef LINK_VIEWER
static int read_cb(void *user, uint64_t off, void *dst, size_t len)
{
    (void)user;
    memcpy(dst, link_file + (size_t)off, len);
    return 0;
}
#endif

int main(void);
void _start(void);
void _start(void)
{
    link_sink = (uint32_t)main();
    for (;;) {
    }
}

int main(void)
{
    ptlf_limits lim;
    ptlf_decoder d;
    ptlf_renderer r;
    ptlf_info in;
    ptlf_camera cam;
    ptlf_planes p;
    ptlf_relight_setup rs;
    ptlf_view v;
    int32_t l[3] = {0, 0, 1 << 14};
    uint32_t acc = 0;
    ptlf_limits_default(&lim);
    acc += (uint32_t)ptlf_workspace_size(&lim);
    acc += (uint32_t)ptlf_open_memory(&d, link_file, link_sink, &lim,
                                      link_ram, 4096);
    acc += (uint32_t)ptlf_get_info(&d, &in);
    acc += (uint32_t)ptlf_get_camera(&d, 0, &cam);
    acc += (uint32_t)ptlf_decode_camera(&d, 0, &p, link_ram + 4096, 65536, 0);
    acc += (uint32_t)ptlf_relight_prepare(&cam, 1, in.tau_q14, l, &rs);
    acc += (uint32_t)ptlf_relight_rows(&rs, &p, 0, 1, PTLF_RGB565,
                                       link_ram, 256);
    acc += (uint32_t)ptlf_render_workspace_size(&lim, 3, 1);
    acc += (uint32_t)ptlf_render_init(&r, &d, link_ram, 8192, 3, 1);
    memset(&v, 0, sizeof v);
    acc += (uint32_t)ptlf_render_set_view(&r, &v);
    acc += (uint32_t)ptlf_render_rows(&r, 0, 8, PTLF_RGB565, link_ram, 320);
#ifdef LINK_MODEL
    /* spec 1.1 §15: a profile 3 camera relit through the decoder (its
     * QUAN records and VDIR); open and render above take profile 3 too */
    acc += (uint32_t)ptlf_relight_prepare_camera(&d, 0, l, &rs);
    acc += (uint32_t)ptlf_relight_rows(&rs, &p, 0, 1, PTLF_RGB565,
                                       link_ram, 256);
#endif
#ifndef LINK_VIEWER
    {
        ptlf_chunk c;
        ptlf_mode_params mp;
        const uint8_t *ip;
        int16_t dir[3];
        uint16_t tri[3];
        uint8_t use;
        char key[256];
        uint32_t kl, vl;
        size_t need;
        int32_t wc[3];
        acc += (uint32_t)ptlf_open_reader(&d, read_cb, 0, link_sink, &lim,
                                          link_ram, 4096);
        acc += ptlf_error_chunk(&d);
        acc += (uint32_t)ptlf_get_light(&d, 0, dir, &use);
        acc += (uint32_t)ptlf_get_triangle(&d, 0, tri);
        acc += (uint32_t)ptlf_get_meta(&d, 0, key, sizeof key, link_ram, 64,
                                       &kl, &vl);
        acc += (uint32_t)ptlf_get_chunk(&d, 0, &c);
        {
            ptlf_model_info mi;
            int32_t qs, qo;
            acc += (uint32_t)ptlf_get_model(&d, &mi);
            acc += (uint32_t)ptlf_get_qlin(&d, 0, &qs, &qo);
            acc += (uint32_t)ptlf_relight_prepare_camera(&d, 1, l, &rs);
        }
        acc += (uint32_t)ptlf_find_chunk(&d, 0, PTLF_CHUNK_LUMF, &c);
        acc += (uint32_t)ptlf_decode_chunk(&d, &c, link_ram, 65536, 0);
        acc += (uint32_t)ptlf_chunk_in_place(&d, &c, &ip, 0);
        acc += (uint32_t)ptlf_camera_buffer_size(&d, 0, &need);
        acc += (uint32_t)ptlf_verify(&d);
        ptlf_mode_defaults(&mp);
        acc += (uint32_t)ptlf_relight_rows_mode(&rs, &cam, &p, &mp, 0, 1,
                                                PTLF_RGB888, link_ram, 384);
        ptlf_world_to_camera(&cam, l, wc);
        acc += (uint32_t)wc[0];
        acc += (uint32_t)(uintptr_t)ptlf_status_name(PTLF_E_IO);
        acc += (uint32_t)(uintptr_t)ptlf_status_message(PTLF_E_IO);
        acc += ptlf_crc32c(0, link_ram, 16);
    }
#endif
    return (int)acc;
}

/* The "flash", "RAM" and sink: zero-initialised storage would be .bss of
 * this file, not of the runtime; the size report counts runtime objects
 * only. */
const uint8_t link_file[64] = {0};
uint8_t link_ram[1 << 17];
volatile uint32_t link_sink;
