/*
 * test_render_model.c - novel views of profile 3 files (spec 1.1 §15.5 in
 * the renderer's taps). A synthetic light field (the built-in scene, 12
 * cameras) gives real geometry: camera records, topology, depth and
 * chromaticity. From it two files are made in memory (p3_file.h) with
 * the same constant luminance: a profile 1 file whose PTM is a5 alone and
 * a profile 3 file whose QUAD9 is its constant term alone. Their relit
 * pixels are the same integers (W_5 = s and W_0 = s; every other weight
 * multiplies code 0), so their views must be the same bytes; with a
 * visibility whose bits are all 1 still the same; with all bits 0 every
 * relit tap is black, so only the background survives.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"
#include "p3_file.h"
#include "scene_builtin.h"
#include "view_setup.h"

#define SCALE 100000u /* s: luminance s c / 2^24 */
#define CODE 120u     /* about 0.72 */

static uint8_t *src;
static size_t src_size;

static int setup(void **state)
{
    synth_config cfg;
    synth_stats st;
    (void)state;
    synth_config_default(&cfg);
    cfg.cameras = 12;
    cfg.lights = 12;
    cfg.size = 32;
    cfg.zstd_level = 0;
    cfg.threads = 2;
    src = ts_synth(&cfg, "render-model", &st, &src_size);
    return src ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    free(src);
    return 0;
}

/* Raw bytes of a chunk of the source file. */
static const uint8_t *chunk_of(ptlf_decoder *d, uint32_t cam, uint32_t type,
                               size_t *len)
{
    ptlf_chunk c;
    const uint8_t *p;
    assert_int_equal(ptlf_find_chunk(d, cam, type, &c), PTLF_OK);
    assert_int_equal(ptlf_chunk_in_place(d, &c, &p, 0), PTLF_OK);
    *len = (size_t)c.raw_length;
    return p;
}

/* profile 1 (model 0) or 3 with visibility bits `bits` (-1: none). */
static uint8_t *make_twin(int model, int bits, size_t *size)
{
    static uint8_t cams[12 * 144], lght[16], topo[4 + 6 * 24], modl[16];
    static uint8_t quan[12 * 72], vdir[P3_OCTA_VDIR_LEN];
    static uint8_t lum[12][9 * 32 * 32], visb[12][6 * 4 * 32];
    ptlf_decoder d;
    void *ws;
    ptlf_limits lim;
    ptlf_info in;
    p3_chunk ch[80];
    size_t n = 0, len, tl;
    uint32_t c, j, k;
    const uint8_t *p;
    ptlf_limits_default(&lim);
    ws = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
    assert_int_equal(ptlf_open_memory(&d, src, src_size, &lim, ws, ptlf_workspace_size(&lim)),
                     PTLF_OK);
    assert_int_equal(ptlf_get_info(&d, &in), PTLF_OK);
    assert_int_equal(in.camera_count, 12);
    memcpy(cams, chunk_of(&d, PTLF_GLOBAL, PTLF_CHUNK_CAMS, &len), sizeof cams);
    p = chunk_of(&d, PTLF_GLOBAL, PTLF_CHUNK_TOPO, &tl);
    assert_true(tl <= sizeof topo);
    memcpy(topo, p, tl);
    for (c = 0; c < 12; c++) {
        uint8_t *r = cams + 144 * c;
        uint32_t px = 32u * 32u;
        assert_int_equal(r[0] | r[1] << 8, 32);
        /* quantisation: front a5 (profile 1) or QUAN's a0 (3) = SCALE, bias 0 */
        memset(r + 72, 0, 72);
        if (!model)
            for (k = 0; k < 6; k++)
                p3_put32(r + 72 + 4 * k, k == 5 ? SCALE : 1u);
        for (j = 0; j < 9; j++) {
            memset(quan + 72 * c + 8 * j, 0, 8);
            p3_put32(quan + 72 * c + 8 * j, j == 0 ? SCALE : 1u);
        }
        memset(lum[c], 0, sizeof lum[c]);
        memset(lum[c] + (model ? 0 : 5) * px, CODE, px);
        memset(visb[c], bits > 0 ? 0xff : 0, sizeof visb[c]);
    }
    memset(lght, 0, sizeof lght);
    p3_put32(lght + 4, 1);
    p3_put16(lght + 12, 16384);
    lght[14] = 1;
    memset(modl, 0, sizeof modl);
    modl[0] = 1;
    modl[1] = 9;
    modl[3] = bits >= 0;
    p3_vdir_octahedron(vdir);
#define ADD(t, cam, ptr, l)                                                    \
    do {                                                                       \
        ch[n].type = (t);                                                      \
        ch[n].camera = (cam);                                                  \
        ch[n].data = (ptr);                                                    \
        ch[n].len = (l);                                                       \
        n++;                                                                   \
    } while (0)
    ADD(PTLF_CHUNK_CAMS, PTLF_GLOBAL, cams, sizeof cams);
    ADD(PTLF_CHUNK_LGHT, PTLF_GLOBAL, lght, sizeof lght);
    ADD(PTLF_CHUNK_TOPO, PTLF_GLOBAL, topo, tl);
    if (model) {
        ADD(PTLF_CHUNK_MODL, PTLF_GLOBAL, modl, 16);
        ADD(PTLF_CHUNK_QUAN, PTLF_GLOBAL, quan, sizeof quan);
        if (bits >= 0)
            ADD(PTLF_CHUNK_VDIR, PTLF_GLOBAL, vdir, sizeof vdir);
    }
    for (c = 0; c < 12; c++) {
        if (!model)
            ADD(PTLF_CHUNK_LUMF, c, lum[c], 6 * 32 * 32);
        p = chunk_of(&d, c, PTLF_CHUNK_CHRM, &len);
        ADD(PTLF_CHUNK_CHRM, c, p, len);
        p = chunk_of(&d, c, PTLF_CHUNK_DPTH, &len);
        ADD(PTLF_CHUNK_DPTH, c, p, len);
        if (model) {
            ADD(PTLF_CHUNK_LUMQ, c, lum[c], 9 * 32 * 32);
            if (bits >= 0)
                ADD(PTLF_CHUNK_VISB, c, visb[c], sizeof visb[c]);
        }
    }
#undef ADD
    {
        uint8_t *f = p3_build(model ? PTLF_PROFILE_LIGHT_FIELD_MODEL
                                    : PTLF_PROFILE_LIGHT_FIELD,
                              PTLF_FLAG_HAS_DEPTH, 12, ch, n, size);
        free(ws);
        return f;
    }
}

/* A view of a file, RGB888, through buffered slots (reader-opened, so
 * nothing is in place) or in place (memory). */
static void view_of(const uint8_t *f, size_t size, int in_place, uint8_t *img,
                    uint32_t w, uint32_t h)
{
    ptlf_decoder d;
    ptlf_renderer r;
    ptlf_limits lim;
    view_params vp;
    ptlf_view v;
    void *ws, *rws;
    size_t n;
    char err[128];
    uint32_t y;
    ptlf_limits_default(&lim);
    lim.max_width = lim.max_height = 64;
    lim.max_cameras = 64;
    ws = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
    assert_int_equal(ptlf_open_memory(&d, f, size, &lim, ws, ptlf_workspace_size(&lim)),
                     PTLF_OK);
    n = ptlf_render_workspace_size(&lim, 3, (uint32_t)in_place);
    rws = aligned_alloc(64, (n + 63) & ~(size_t)63);
    assert_int_equal(ptlf_render_init(&r, &d, rws, n, 3, (uint32_t)in_place), PTLF_OK);
    view_params_default(&vp);
    vp.width = w;
    vp.height = h;
    vp.background[0] = 1;
    vp.background[1] = 2;
    vp.background[2] = 3;
    assert_int_equal(view_to_runtime(&vp, &v, err, sizeof err), 0);
    assert_int_equal(ptlf_render_set_view(&r, &v), PTLF_OK);
    for (y = 0; y < h; y += 7)
        assert_int_equal(ptlf_render_rows(&r, y, h - y < 7 ? h - y : 7, PTLF_RGB888,
                                          img + (size_t)y * w * 3, (size_t)w * 3),
                         PTLF_OK);
    free(rws);
    free(ws);
}

#define VW 96
#define VH 80

static void test_views_match_profile1(void **state)
{
    static uint8_t a[VW * VH * 3], b[VW * VH * 3], z[VW * VH * 3];
    size_t s1, s3, s3v, s3z, i, fg = 0;
    uint8_t *f1 = make_twin(0, -1, &s1);
    uint8_t *f3 = make_twin(1, -1, &s3);
    uint8_t *f3v = make_twin(1, 1, &s3v);
    uint8_t *f3z = make_twin(1, 0, &s3z);
    int ip;
    (void)state;
    for (ip = 0; ip < 2; ip++) {
        view_of(f1, s1, ip, a, VW, VH);
        view_of(f3, s3, ip, b, VW, VH);
        assert_memory_equal(a, b, sizeof a);
        view_of(f3v, s3v, ip, b, VW, VH);
        assert_memory_equal(a, b, sizeof a);
        view_of(f3z, s3z, ip, z, VW, VH);
        for (i = 0; i < VW * VH; i++) {
            const uint8_t *p = a + 3 * i, *q = z + 3 * i;
            int bg = p[0] == 1 && p[1] == 2 && p[2] == 3;
            if (bg) {
                assert_memory_equal(p, q, 3);
            } else {
                fg++;
                /* a shadowed tap is black: at most the background's share */
                assert_true(q[0] <= 1 && q[1] <= 2 && q[2] <= 3);
            }
        }
    }
    printf("profile 3 views: byte-identical to the profile 1 twin, %zu object pixels\n",
           fg / 2);
    assert_true(fg / 2 > VW * VH / 10);
    free(f1);
    free(f3);
    free(f3v);
    free(f3z);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_views_match_profile1),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
