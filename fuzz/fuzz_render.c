/*
 * fuzz_render.c - libFuzzer target for the novel-view renderer: open the
 * container (as fuzz_container.c does; CRCs may be fixed up so mutations
 * get past them), bind a renderer with slots and in-place mode from the
 * trailer, and render small views whose eye, target, up, light, field of
 * view and size come from the trailer, including degenerate ones. Every
 * status must be known, output buffers are canary-guarded, and a frame
 * rendered in strips must equal the frame rendered at once.
 */
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "ptlf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int32_t coord(fz_src *s)
{
    /* mostly plausible positions (|x| < 8 units), sometimes anything */
    uint8_t k = fz_u8(s);
    int32_t v = fz_i32(s);
    return (k & 7u) == 0 ? v : (int32_t)(v % (8 << 16));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in;
    fz_src p;
    ptlf_limits lim;
    ptlf_decoder d;
    ptlf_renderer r;
    uint8_t *ws = NULL, *rws = NULL;
    size_t wsn, rwsn;
    uint32_t slots, inplace, f;
    ptlf_status s;

    fz_split(data, size, &in);
    fz_src_init(&p, in.trailer, in.trailer_size);
    fz_fix_crcs(in.file, in.file_size, fz_u8(&p) & 7u);
    ptlf_limits_default(&lim);
    lim.max_width = lim.max_height = 256; /* keep slot buffers small */
    lim.max_cameras = 64;
    wsn = ptlf_workspace_size(&lim);
    ws = fz_xmalloc(wsn);
    s = fz_status(ptlf_open_memory(&d, in.file, in.file_size, &lim, ws, wsn),
                  "open");
    if (s != PTLF_OK)
        goto done;
    slots = 3u + fz_u8(&p) % 6u;
    inplace = fz_u8(&p) & 1u;
    rwsn = ptlf_render_workspace_size(&lim, slots, inplace);
    FZ_ASSERT(rwsn > 0, "render workspace size 0 for valid arguments");
    rws = aligned_alloc(64, (rwsn + 63) & ~(size_t)63);
    s = fz_status(ptlf_render_init(&r, &d, rws, rwsn, slots, inplace), "init");
    if (s != PTLF_OK)
        goto done;
    for (f = 0; f < 3; f++) {
        ptlf_view v;
        fz_buf whole, strips;
        uint32_t y, strip, k;
        ptlf_status a, b = PTLF_OK;
        ptlf_pixel_format fmt = (fz_u8(&p) & 1u) ? PTLF_RGB565 : PTLF_RGB888;
        size_t bpp = fmt == PTLF_RGB565 ? 2 : 3, stride;
        memset(&v, 0, sizeof v);
        for (k = 0; k < 3; k++) {
            v.eye_q16[k] = coord(&p);
            v.target_q16[k] = coord(&p) / 16;
            v.up_q16[k] = coord(&p);
            v.light_q16[k] = fz_i32(&p) % (1 << 25);
        }
        if (f == 0 && in.trailer_size == 0) { /* a sensible default view */
            v.eye_q16[2] = 3 << 16;
            v.up_q16[1] = 1 << 16;
            v.light_q16[2] = 1 << 16;
            memset(v.target_q16, 0, sizeof v.target_q16);
        }
        v.tan_half_fov_q16 = f == 0 && in.trailer_size == 0 ? 24000 : fz_u32(&p) % 8000000u;
        v.width = 1u + fz_u8(&p) % 24u;
        v.height = 1u + fz_u8(&p) % 24u;
        if (fz_u8(&p) == 255)
            v.width = 100000; /* out of range */
        s = fz_status(ptlf_render_set_view(&r, &v), "set_view");
        if (s != PTLF_OK)
            continue;
        stride = v.width * bpp + (fz_u8(&p) & 3u);
        fz_buf_init(&whole, stride * v.height, 0);
        fz_buf_init(&strips, stride * v.height, 0);
        a = fz_status(ptlf_render_rows(&r, 0, v.height, fmt, whole.data, stride),
                      "render_rows");
        strip = 1u + fz_u8(&p) % 5u;
        for (y = 0; y < v.height && b == PTLF_OK; y += strip) {
            uint32_t n = y + strip > v.height ? v.height - y : strip;
            b = fz_status(ptlf_render_rows(&r, y, n, fmt, strips.data + y * stride,
                                           stride),
                          "render_rows strip");
        }
        fz_buf_check(&whole, "render whole");
        fz_buf_check(&strips, "render strips");
        if (a == PTLF_OK && b == PTLF_OK)
            for (y = 0; y < v.height; y++)
                FZ_ASSERT(!memcmp(whole.data + y * stride, strips.data + y * stride,
                                  v.width * bpp),
                          "strips differ from the whole frame at row %u", y);
        fz_buf_free(&whole);
        fz_buf_free(&strips);
        /* Out-of-range rows are an argument error. */
        {
            uint8_t one[64 * 3];
            FZ_ASSERT(ptlf_render_rows(&r, v.height, 1, PTLF_RGB888, one,
                                       sizeof one) == PTLF_E_ARGUMENT ||
                          r.sticky != PTLF_OK,
                      "rows beyond the view accepted");
        }
    }
done:
    free(rws);
    free(ws);
    free(in.file);
    return 0;
}
