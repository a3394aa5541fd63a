/*
 * test_container.c - writer -> decoder round trips, every single-byte
 * corruption caught, reader and memory paths agree, limits, workspace,
 * sticky errors.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

static void test_crc32c_check_value(void **state)
{
    (void)state;
    assert_int_equal(ptlf_crc32c(0, "123456789", 9), 0xE3069283u);
    assert_int_equal(ptlf_crc32c(0, "", 0), 0u);
    /* Incremental equals one-shot. */
    assert_int_equal(ptlf_crc32c(ptlf_crc32c(0, "1234", 4), "56789", 5),
                     0xE3069283u);
}

static void check_planes(ts_decoder *td, ts_container *t, int back, int lf)
{
    uint32_t i;
    for (i = 0; i < t->camera_count; i++) {
        size_t px = (size_t)t->cams[i].width * t->cams[i].height, j, need;
        uint8_t *buf;
        ptlf_planes p;
        assert_int_equal(ptlf_camera_buffer_size(&td->d, i, &need), PTLF_OK);
        buf = malloc(need);
        assert_int_equal(ptlf_decode_camera(&td->d, i, &p, buf, need, 0),
                         PTLF_OK);
        assert_memory_equal(p.lum_front, t->lumf[i], 6 * px);
        assert_memory_equal(p.chroma, t->chrm[i], 3 * px);
        if (back)
            assert_memory_equal(p.lum_back, t->lumb[i], 6 * px);
        else
            assert_null(p.lum_back);
        if (lf) {
            for (j = 0; j < px; j++)
                assert_int_equal(p.depth_le[2 * j] | p.depth_le[2 * j + 1] << 8,
                                 t->dpth[i][j]);
        } else {
            assert_null(p.depth_le);
        }
        free(buf);
    }
}

static void roundtrip(int lf, int back, int level, ptlfw_filter_mode f)
{
    ts_container t;
    ts_decoder td;
    ptlf_info in;
    ptlf_camera cam;
    char key[256];
    uint8_t val[64];
    uint32_t kl, vl;
    assert_int_equal(ts_make(&t, lf, back, level, f, 13, 7, 42), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    assert_int_equal(ptlf_get_info(&td.d, &in), PTLF_OK);
    assert_int_equal(in.camera_count, lf ? 6 : 1);
    assert_int_equal(in.file_size, t.size);
    assert_int_equal(in.meta_count, 2);
    assert_int_equal(in.triangle_count, lf ? 8 : 0);
    /* Metadata comes back sorted. */
    assert_int_equal(ptlf_get_meta(&td.d, 0, key, sizeof key, val, sizeof val,
                                   &kl, &vl),
                     PTLF_OK);
    assert_string_equal(key, "object");
    assert_int_equal(vl, 5);
    assert_memory_equal(val, "noise", 5);
    assert_int_equal(ptlf_get_meta(&td.d, 1, key, sizeof key, val, sizeof val,
                                   &kl, &vl),
                     PTLF_OK);
    assert_string_equal(key, "producer");
    assert_int_equal(ptlf_get_camera(&td.d, 0, &cam), PTLF_OK);
    assert_memory_equal(&cam, &t.cams[0], sizeof cam);
    assert_int_equal(ptlf_verify(&td.d), PTLF_OK);
    check_planes(&td, &t, back, lf);
    ts_close(&td);
    ts_free(&t);
}

static void test_roundtrip_2d_raw(void **s) { (void)s; roundtrip(0, 0, 0, PTLFW_FILTER_OFF); }
static void test_roundtrip_2d_zstd(void **s) { (void)s; roundtrip(0, 0, 3, PTLFW_FILTER_AUTO); }
static void test_roundtrip_lf_raw(void **s) { (void)s; roundtrip(1, 1, 0, PTLFW_FILTER_OFF); }
static void test_roundtrip_lf_zstd_filter(void **s) { (void)s; roundtrip(1, 1, 5, PTLFW_FILTER_ON); }
static void test_roundtrip_lf_front_only(void **s) { (void)s; roundtrip(1, 0, 1, PTLFW_FILTER_AUTO); }

/* The writer is deterministic: same planes, same bytes. */
static void test_writer_deterministic(void **state)
{
    ts_container a, b;
    (void)state;
    assert_int_equal(ts_make(&a, 1, 1, 3, PTLFW_FILTER_AUTO, 9, 9, 7), 0);
    assert_int_equal(ts_make(&b, 1, 1, 3, PTLFW_FILTER_AUTO, 9, 9, 7), 0);
    assert_int_equal(a.size, b.size);
    assert_memory_equal(a.data, b.data, a.size);
    ts_free(&a);
    ts_free(&b);
}

/* Full check of a file as `ptlf verify` does it: open, verify, decode all. */
static ptlf_status full_check(const uint8_t *data, size_t size)
{
    ts_decoder td;
    ptlf_info in;
    uint32_t i;
    ptlf_status s = ts_open(&td, data, size);
    if (s == PTLF_OK)
        s = ptlf_verify(&td.d);
    if (s == PTLF_OK) {
        ptlf_get_info(&td.d, &in);
        for (i = 0; i < in.chunk_count && s == PTLF_OK; i++) {
            ptlf_chunk c;
            uint8_t *buf;
            s = ptlf_get_chunk(&td.d, i, &c);
            if (s != PTLF_OK)
                break;
            buf = malloc((size_t)c.raw_length + 1);
            s = ptlf_decode_chunk(&td.d, &c, buf, (size_t)c.raw_length, 0);
            free(buf);
        }
    }
    ts_close(&td);
    return s;
}

/* Every single changed byte anywhere in a file is reported. */
static void flip_every_byte(int level)
{
    ts_container t;
    size_t i;
    assert_int_equal(ts_make(&t, 1, 1, level, PTLFW_FILTER_AUTO, 5, 4, 3), 0);
    assert_int_equal(full_check(t.data, t.size), PTLF_OK);
    for (i = 0; i < t.size; i++) {
        uint8_t *copy = malloc(t.size);
        ptlf_status s;
        memcpy(copy, t.data, t.size);
        copy[i] ^= (uint8_t)(1u << (i % 8));
        s = full_check(copy, t.size);
        if (s == PTLF_OK)
            fail_msg("flipped byte %zu not detected", i);
        free(copy);
    }
    ts_free(&t);
}

static void test_flip_every_byte_raw(void **s) { (void)s; flip_every_byte(0); }
static void test_flip_every_byte_zstd(void **s) { (void)s; flip_every_byte(3); }

/* Every truncation gives a defined failure, never success. */
static void test_every_truncation(void **state)
{
    ts_container t;
    size_t n;
    (void)state;
    assert_int_equal(ts_make(&t, 1, 1, 3, PTLFW_FILTER_AUTO, 5, 4, 9), 0);
    for (n = 0; n < t.size; n++) {
        uint8_t *copy = malloc(n ? n : 1);
        ptlf_status s;
        memcpy(copy, t.data, n);
        s = full_check(copy, n);
        assert_int_equal(s, PTLF_E_TRUNCATED);
        free(copy);
    }
    ts_free(&t);
}

typedef struct mem_src {
    const uint8_t *p;
    size_t n;
    int reads;
} mem_src;

static int mem_read(void *user, uint64_t off, void *dst, size_t len)
{
    mem_src *m = user;
    m->reads++;
    if (off > m->n || len > m->n - off)
        return -1;
    memcpy(dst, m->p + off, len);
    return 0;
}

/* Opening through a reader with a tiny staging block gives the same
 * answers and bytes as opening the memory. */
static void reader_matches_memory(uint32_t w, uint32_t h)
{
    ts_container t;
    ts_decoder td;
    ptlf_decoder rd;
    ptlf_limits lim;
    mem_src src;
    void *ws;
    uint32_t i;
    ptlf_info a, b;
    assert_int_equal(ts_make(&t, 1, 1, 3, PTLFW_FILTER_AUTO, w, h, 5), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    ptlf_limits_default(&lim);
    lim.io_block = 512;
    ws = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
    src.p = t.data;
    src.n = t.size;
    src.reads = 0;
    assert_int_equal(ptlf_open_reader(&rd, mem_read, &src, t.size, &lim, ws,
                                      ptlf_workspace_size(&lim)),
                     PTLF_OK);
    memset(&a, 0, sizeof a); /* struct padding */
    memset(&b, 0, sizeof b);
    ptlf_get_info(&td.d, &a);
    ptlf_get_info(&rd, &b);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(ptlf_verify(&rd), PTLF_OK);
    for (i = 0; i < a.chunk_count; i++) {
        ptlf_chunk c1, c2;
        uint8_t *x, *y;
        ptlf_get_chunk(&td.d, i, &c1);
        ptlf_get_chunk(&rd, i, &c2);
        assert_memory_equal(&c1, &c2, sizeof c1);
        x = malloc((size_t)c1.raw_length);
        y = malloc((size_t)c1.raw_length);
        assert_int_equal(ptlf_decode_chunk(&td.d, &c1, x, (size_t)c1.raw_length, 0), PTLF_OK);
        assert_int_equal(ptlf_decode_chunk(&rd, &c2, y, (size_t)c2.raw_length, 0), PTLF_OK);
        assert_memory_equal(x, y, (size_t)c1.raw_length);
        free(x);
        free(y);
    }
    assert_true(src.reads > 0);
    free(ws);
    ts_close(&td);
    ts_free(&t);
}

static void test_reader_matches_memory(void **s) { (void)s; reader_matches_memory(31, 17); }
/* Planes far larger than zstd's 128 KiB block and the staging block. */
static void test_reader_matches_memory_large(void **s) { (void)s; reader_matches_memory(400, 300); }

static void test_reader_io_error(void **state)
{
    ts_container t;
    ptlf_decoder rd;
    ptlf_limits lim;
    mem_src src;
    void *ws;
    (void)state;
    assert_int_equal(ts_make(&t, 0, 0, 0, PTLFW_FILTER_OFF, 4, 4, 5), 0);
    ptlf_limits_default(&lim);
    ws = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
    src.p = t.data;
    src.n = 100; /* the callback fails past 100 bytes */
    assert_int_equal(ptlf_open_reader(&rd, mem_read, &src, t.size, &lim, ws,
                                      ptlf_workspace_size(&lim)),
                     PTLF_E_IO);
    /* Sticky: later calls report the same. */
    {
        ptlf_info in;
        assert_int_equal(ptlf_get_info(&rd, &in), PTLF_E_IO);
    }
    free(ws);
    ts_free(&t);
}

static void test_limits_and_workspace(void **state)
{
    ts_container t;
    ptlf_decoder d;
    ptlf_limits lim;
    void *ws;
    size_t n;
    (void)state;
    assert_int_equal(ts_make(&t, 1, 1, 3, PTLFW_FILTER_AUTO, 16, 8, 5), 0);
    ptlf_limits_default(&lim);
    n = ptlf_workspace_size(&lim);
    assert_true(n > 0);
    ws = aligned_alloc(64, (n + 63) & ~(size_t)63);
    /* Too small a workspace, a misaligned one. */
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim, ws, n - 1),
                     PTLF_E_WORKSPACE);
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim,
                                      (uint8_t *)ws + 1, n - 8),
                     PTLF_E_WORKSPACE);
    /* Caller limits. */
    lim.max_width = 15;
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim, ws, n),
                     PTLF_E_LIMIT);
    ptlf_limits_default(&lim);
    lim.max_cameras = 5;
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim, ws, n),
                     PTLF_E_LIMIT);
    /* Invalid limits are an argument error; workspace size says 0. */
    lim.max_cameras = 0;
    assert_int_equal(ptlf_workspace_size(&lim), 0);
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim, ws, n),
                     PTLF_E_ARGUMENT);
    /* zstd off: the workspace shrinks, and ZSTD chunks are refused. */
    ptlf_limits_default(&lim);
    lim.use_zstd = 0;
    assert_true(ptlf_workspace_size(&lim) < n);
    assert_int_equal(ptlf_open_memory(&d, t.data, t.size, &lim, ws,
                                      ptlf_workspace_size(&lim)),
                     PTLF_OK);
    {
        ptlf_chunk c;
        uint8_t buf[16 * 8 * 6];
        assert_int_equal(ptlf_find_chunk(&d, 0, PTLF_CHUNK_LUMF, &c), PTLF_OK);
        assert_int_equal(c.codec, PTLF_CODEC_ZSTD);
        assert_int_equal(ptlf_decode_chunk(&d, &c, buf, sizeof buf, 0),
                         PTLF_E_UNSUPPORTED);
    }
    free(ws);
    ts_free(&t);
}

static void test_api_misuse(void **state)
{
    ts_container t;
    ts_decoder td;
    ptlf_chunk c;
    ptlf_camera cam;
    uint8_t small[4];
    const uint8_t *p;
    ptlf_decoder closed;
    ptlf_info in;
    (void)state;
    memset(&closed, 0, sizeof closed);
    assert_int_equal(ptlf_get_info(&closed, &in), PTLF_E_STATE);
    assert_int_equal(ptlf_get_info(NULL, &in), PTLF_E_ARGUMENT);
    assert_int_equal(ts_make(&t, 0, 0, 0, PTLFW_FILTER_OFF, 4, 4, 5), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    assert_int_equal(ptlf_get_camera(&td.d, 1, &cam), PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_find_chunk(&td.d, 0, PTLF_CHUNK_DPTH, &c),
                     PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_find_chunk(&td.d, 0, PTLF_CHUNK_LUMF, &c), PTLF_OK);
    assert_int_equal(ptlf_decode_chunk(&td.d, &c, small, sizeof small, 0),
                     PTLF_E_BUFFER);
    /* A raw chunk is usable in place, at a 64-byte aligned file offset. */
    assert_int_equal(ptlf_chunk_in_place(&td.d, &c, &p, 0), PTLF_OK);
    assert_ptr_equal(p, t.data + c.offset);
    assert_int_equal(c.offset % 64, 0);
    /* A forged entry is refused rather than trusted. */
    c.offset += 64;
    assert_int_equal(ptlf_decode_chunk(&td.d, &c, small, sizeof small, 0),
                     PTLF_E_ARGUMENT);
    assert_string_equal(ptlf_status_name(PTLF_E_CHUNK_CRC), "PTLF_E_CHUNK_CRC");
    assert_string_equal(ptlf_status_name((ptlf_status)99), "PTLF_E_?");
    ts_close(&td);
    ts_free(&t);
}

static int count_temporaries(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    size_t pl = strlen(prefix);
    while (d && (e = readdir(d)))
        if (!strncmp(e->d_name, prefix, pl) && strstr(e->d_name, ".tmp."))
            n++;
    if (d)
        closedir(d);
    return n;
}

/* Write a 6-camera container over path with the given file size limit.
 * Returns the writer's result (0 ok, -1 failed). */
static int write_over(const char *path, rlim_t limit)
{
    ts_container t;
    ptlfw_desc d;
    ptlfw_writer *w;
    char err[256];
    int rc;
    uint16_t tris[1][3] = {{0, 1, 2}};
    ptlfw_light l = {{0, 0, 16384}, 1};
    uint32_t i;
    if (ts_make(&t, 1, 1, 0, PTLFW_FILTER_OFF, 64, 64, 3) != 0)
        return -2;
    if (limit) {
        struct rlimit rl = {limit, limit};
        signal(SIGXFSZ, SIG_IGN); /* get EFBIG instead of dying */
        setrlimit(RLIMIT_FSIZE, &rl);
    }
    memset(&d, 0, sizeof d);
    d.profile = PTLF_PROFILE_LIGHT_FIELD;
    d.flags = PTLF_FLAG_HAS_BACK | PTLF_FLAG_HAS_DEPTH;
    d.camera_count = 6;
    d.cameras = t.cams;
    d.light_count = 1;
    d.lights = &l;
    d.triangle_count = 1;
    d.triangles = (const uint16_t(*)[3])tris;
    w = ptlfw_open(path, &d, NULL, err, sizeof err);
    rc = w ? 0 : -1;
    for (i = 0; rc == 0 && i < 6; i++)
        rc = ptlfw_add_camera(w, t.lumf[i], t.lumb[i], t.chrm[i], t.dpth[i],
                              err, sizeof err);
    if (w && rc == 0)
        rc = ptlfw_finish(w, err, sizeof err);
    else if (w)
        ptlfw_abort(w);
    ts_free(&t);
    return rc;
}

/* A write that fails half way (here: the file size limit, as a full disk
 * would) leaves the old destination intact and no temporary behind; an
 * abandoned writer likewise; a successful one replaces the file. */
static void test_atomic_output(void **state)
{
    const char *path = "/tmp/ptlf-atomic-test.ptlf";
    FILE *f;
    char buf[32] = {0};
    pid_t pid;
    int status;
    (void)state;
    f = fopen(path, "w");
    fputs("precious", f);
    fclose(f);
    pid = fork();
    if (pid == 0) {
        _exit(write_over(path, 100000) == -1 ? 0 : 1);
    }
    assert_true(pid > 0);
    waitpid(pid, &status, 0);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(buf, sizeof buf, f));
    fclose(f);
    assert_string_equal(buf, "precious");
    assert_int_equal(count_temporaries("/tmp", "ptlf-atomic-test.ptlf"), 0);
    /* Now without the limit: replaced by a valid container. */
    assert_int_equal(write_over(path, 0), 0);
    {
        size_t n;
        uint8_t *data = ts_read_file(path, &n);
        ts_decoder td;
        assert_int_equal(ts_open(&td, data, n), PTLF_OK);
        assert_int_equal(ptlf_verify(&td.d), PTLF_OK);
        ts_close(&td);
        free(data);
    }
    assert_int_equal(count_temporaries("/tmp", "ptlf-atomic-test.ptlf"), 0);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc32c_check_value),
        cmocka_unit_test(test_roundtrip_2d_raw),
        cmocka_unit_test(test_roundtrip_2d_zstd),
        cmocka_unit_test(test_roundtrip_lf_raw),
        cmocka_unit_test(test_roundtrip_lf_zstd_filter),
        cmocka_unit_test(test_roundtrip_lf_front_only),
        cmocka_unit_test(test_writer_deterministic),
        cmocka_unit_test(test_flip_every_byte_raw),
        cmocka_unit_test(test_flip_every_byte_zstd),
        cmocka_unit_test(test_every_truncation),
        cmocka_unit_test(test_reader_matches_memory),
        cmocka_unit_test(test_reader_matches_memory_large),
        cmocka_unit_test(test_reader_io_error),
        cmocka_unit_test(test_limits_and_workspace),
        cmocka_unit_test(test_api_misuse),
        cmocka_unit_test(test_atomic_output),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
