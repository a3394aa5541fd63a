/*
 * test_zstd_hook.c - ptlf_set_zstd_hook, the caller's zstd decompressor:
 * on every conformance vector, a decoder whose hook is libzstd's
 * whole-frame ZSTD_decompress gives the same status for every chunk, and
 * the same bytes, as the built-in block-by-block decoder, opened from
 * memory and through a read callback. The runtime checks the frame header,
 * the walk and the block headers itself (spec §7) before any hook runs,
 * so the one place the two may differ is a compressed block decoding past
 * a small window's Block_Maximum_Size, which a whole-frame decode cannot
 * see: then the hook path may accept what the built-in one refuses.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"

#include <dirent.h>
#include <zstd.h>

typedef struct mem_src {
    const uint8_t *p;
    size_t n;
} mem_src;

static int read_mem(void *user, uint64_t off, void *dst, size_t len)
{
    const mem_src *m = (const mem_src *)user;
    if (off > m->n || len > m->n - off)
        return -1;
    memcpy(dst, m->p + off, len);
    return 0;
}

static int calls;

static int hook_libzstd(void *user, const uint8_t *frame, size_t frame_len,
                        uint8_t *dst, size_t raw_length)
{
    size_t r = ZSTD_decompress(dst, raw_length, frame, frame_len);
    (void)user;
    calls++;
    return ZSTD_isError(r) || r != raw_length ? -1 : 0;
}

/* Open (memory or reader), optionally hook, decode every chunk in index
 * order; the first failure's status, and the decoded bytes (crc). */
static ptlf_status decode_file(const uint8_t *data, size_t size, int reader,
                               int hooked, uint32_t *crc)
{
    ptlf_limits lim;
    ptlf_decoder d;
    ptlf_info in;
    mem_src m = {data, size};
    size_t wsn;
    void *ws;
    ptlf_status s;
    uint32_t i;
    ptlf_limits_default(&lim);
    lim.io_block = 512;
    if (hooked)
        lim.use_zstd = 0; /* the hook alone decodes zstd */
    wsn = ptlf_workspace_size(&lim);
    ws = aligned_alloc(64, (wsn + 63) & ~(size_t)63);
    s = reader ? ptlf_open_reader(&d, read_mem, &m, size, &lim, ws, wsn)
               : ptlf_open_memory(&d, data, size, &lim, ws, wsn);
    *crc = 0;
    if (s == PTLF_OK && hooked)
        assert_int_equal(ptlf_set_zstd_hook(&d, hook_libzstd, NULL), PTLF_OK);
    if (s == PTLF_OK)
        s = ptlf_get_info(&d, &in);
    for (i = 0; s == PTLF_OK && i < in.chunk_count; i++) {
        ptlf_chunk c;
        uint8_t *buf;
        size_t cap;
        s = ptlf_get_chunk(&d, i, &c);
        if (s != PTLF_OK || c.camera == PTLF_GLOBAL)
            continue;
        cap = (size_t)c.raw_length + (size_t)c.stored_length + 1; /* staging */
        buf = malloc(cap);
        s = ptlf_decode_chunk(&d, &c, buf, cap, 0);
        if (s == PTLF_OK)
            *crc = ptlf_crc32c(*crc, buf, (size_t)c.raw_length);
        free(buf);
    }
    free(ws);
    return s;
}

static void test_hook_matches_builtin(void **state)
{
    static const char *dirs[] = {"tests/conformance/valid",
                                 "tests/conformance/invalid"};
    int k, files = 0, differ = 0;
    (void)state;
    calls = 0;
    for (k = 0; k < 2; k++) {
        struct dirent **list;
        int n = scandir(dirs[k], &list, NULL, alphasort), i;
        assert_true(n > 0);
        for (i = 0; i < n; i++) {
            char path[4096];
            size_t size;
            uint8_t *data;
            int reader;
            size_t len = strlen(list[i]->d_name);
            if (len < 5 || strcmp(list[i]->d_name + len - 5, ".ptlf")) {
                free(list[i]);
                continue;
            }
            snprintf(path, sizeof path, "%s/%s", dirs[k], list[i]->d_name);
            data = ts_read_file(path, &size);
            assert_non_null(data);
            for (reader = 0; reader < 2; reader++) {
                uint32_t cb, ch;
                ptlf_status sb = decode_file(data, size, reader, 0, &cb);
                ptlf_status sh = decode_file(data, size, reader, 1, &ch);
                if (sb == sh && (sb != PTLF_OK || cb == ch))
                    continue;
                differ++;
                /* only a compressed block past a small window's limit */
                if (!(sb == PTLF_E_ZSTD_DATA && sh == PTLF_OK &&
                      strstr(list[i]->d_name, "compressed_block_over"))) {
                    print_error("%s (%s): built-in %s, hook %s\n", path,
                                reader ? "reader" : "memory",
                                ptlf_status_name(sb), ptlf_status_name(sh));
                    fail();
                }
            }
            files++;
            free(data);
            free(list[i]);
        }
        free(list);
    }
    printf("zstd hook against the built-in decoder: %d vectors, %d hook "
           "calls, %d runs differ (compressed blocks past a 1 KiB window)\n",
           files, calls, differ);
    assert_true(files > 150);
    assert_true(calls > 100);
}

static void test_hook_arguments(void **state)
{
    ptlf_decoder d;
    (void)state;
    memset(&d, 0, sizeof d);
    assert_int_equal(ptlf_set_zstd_hook(NULL, hook_libzstd, NULL),
                     PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_set_zstd_hook(&d, hook_libzstd, NULL), PTLF_E_STATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hook_matches_builtin),
        cmocka_unit_test(test_hook_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
