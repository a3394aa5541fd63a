/*
 * conformance_runner.c - runs the runtime over tests/conformance: every
 * valid vector must open, verify, decode to the expected plane checksums
 * and relight to the expected pixel checksums; every invalid vector must
 * fail at the expected stage with the expected status. The vectors and
 * their .expect files come from gen_vectors.py, written from the spec
 * without this code (format in tests/conformance/README.md).
 *
 * Each vector is run twice: opened from memory and through a read
 * callback with a small staging block.
 *
 * Built with -DPTLF_NO_ZSTD (the cross targets have no zstd), a vector
 * with a ZSTD chunk whose run stops at PTLF_E_UNSUPPORTED is skipped and
 * counted, not failed.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf.h"
#include "memory_source.h"

static int failures, checks, skipped, p3_refused, p4_refused;

static void fail(const char *vec, const char *mode, const char *fmt,
                 const char *a, unsigned long long x, unsigned long long y)
{
    failures++;
    fprintf(stderr, "FAIL %s [%s]: ", vec, mode);
    fprintf(stderr, fmt, a, x, y);
    fputc('\n', stderr);
}

#ifdef PTLF_NO_ZSTD
/* Whether the file's index (read raw, as far as it lies in the file) has a
 * chunk with codec ZSTD: such vectors cannot be checked without zstd. */
static int has_zstd_chunk(const uint8_t *p, size_t n)
{
    uint32_t count, i;
    if (n < PTLF_HEADER_SIZE)
        return 0;
    count = (uint32_t)p[32] | (uint32_t)p[33] << 8 | (uint32_t)p[34] << 16 |
            (uint32_t)p[35] << 24;
    for (i = 0; i < count && PTLF_HEADER_SIZE +
                                 (uint64_t)(i + 1) * PTLF_INDEX_ENTRY_SIZE <= n;
         i++)
        if (p[PTLF_HEADER_SIZE + (size_t)i * PTLF_INDEX_ENTRY_SIZE + 8] ==
            PTLF_CODEC_ZSTD)
            return 1;
    return 0;
}
#endif

/* A run that needs zstd in a build without it. */
static int skip_no_zstd(ptlf_status s, const uint8_t *data, size_t size)
{
#ifdef PTLF_NO_ZSTD
    return s == PTLF_E_UNSUPPORTED && has_zstd_chunk(data, size);
#else
    (void)s;
    (void)data;
    (void)size;
    return 0;
#endif
}

static uint32_t fourcc(const char *t)
{
    return PTLF_FOURCC(t[0], t[1], t[2], t[3]);
}

/* Decode every per-camera chunk in index order (stage "decode"). */
static ptlf_status decode_all(ptlf_decoder *d)
{
    ptlf_info in;
    uint32_t i;
    ptlf_status s = ptlf_get_info(d, &in);
    for (i = 0; s == PTLF_OK && i < in.chunk_count; i++) {
        ptlf_chunk c;
        uint8_t *buf;
        s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK || c.camera == PTLF_GLOBAL)
            continue;
        buf = malloc((size_t)c.raw_length + 1);
        s = ptlf_decode_chunk(d, &c, buf, (size_t)c.raw_length, 0);
        free(buf);
    }
    return s;
}

/* The same relight in strips of 1 and 3 rows (RGB888 and RGB565) must
 * give the bytes of the whole image, and RGB565 those of spec §9.5. */
static void check_strips(const char *vec, const char *mode,
                         const ptlf_relight_setup *rs, const ptlf_planes *pl,
                         const uint8_t *rgb)
{
    uint32_t w = pl->width, h = pl->height, r0, n, i, bad = 0;
    uint8_t *s888 = malloc((size_t)w * 3 * 3);
    uint16_t *s565 = malloc((size_t)w * 2);
    checks++;
    for (n = 1; n <= 3; n += 2)
        for (r0 = 0; r0 < h; r0 += n) {
            uint32_t k = h - r0 < n ? h - r0 : n;
            if (ptlf_relight_rows(rs, pl, r0, k, PTLF_RGB888, s888,
                                  (size_t)w * 3) != PTLF_OK ||
                memcmp(s888, rgb + (size_t)r0 * w * 3, (size_t)k * w * 3))
                bad++;
        }
    for (r0 = 0; r0 < h; r0++) {
        if (ptlf_relight_rows(rs, pl, r0, 1, PTLF_RGB565, s565,
                              (size_t)w * 2) != PTLF_OK)
            bad++;
        for (i = 0; i < w; i++) {
            const uint8_t *c = rgb + ((size_t)r0 * w + i) * 3;
            if (s565[i] != ((c[0] >> 3) << 11 | (c[1] >> 2) << 5 | (c[2] >> 3)))
                bad++;
        }
    }
    if (bad)
        fail(vec, mode, "relight strips / RGB565%s: %llu differences", "",
             bad, 0);
    free(s888);
    free(s565);
}

static unsigned long long num(const char *s)
{
    return strtoull(s, NULL, 0);
}

/* Returns 1 when the vector was skipped (it needs zstd). */
static int check_valid(const char *vec, const char *mode, ptlf_decoder *d,
                       FILE *ex, const uint8_t *data, size_t size)
{
    char line[1024];
    ptlf_info in;
    ptlf_status s = ptlf_verify(d);
    if (skip_no_zstd(s, data, size))
        return 1;
    if (s != PTLF_OK) {
        fail(vec, mode, "verify: %s", ptlf_status_name(s), 0, 0);
        return 0;
    }
    s = decode_all(d);
    if (skip_no_zstd(s, data, size))
        return 1;
    if (s != PTLF_OK) {
        fail(vec, mode, "decode: %s", ptlf_status_name(s), 0, 0);
        return 0;
    }
    ptlf_get_info(d, &in);
    rewind(ex);
    while (fgets(line, sizeof line, ex)) {
        char *tok[16];
        int n = 0;
        char *p = strtok(line, " \t\r\n");
        while (p && n < 16) {
            tok[n++] = p;
            p = strtok(NULL, " \t\r\n");
        }
        if (n == 0 || tok[0][0] == '#')
            continue;
#define FIELD(name, value)                                                     \
    if (!strcmp(tok[0], name) && n >= 2) {                                     \
        checks++;                                                              \
        if ((unsigned long long)(value) != num(tok[1]))                        \
            fail(vec, mode, "%s: got %llu, expected %llu", name,               \
                 (unsigned long long)(value), num(tok[1]));                    \
        continue;                                                              \
    }
        FIELD("profile", in.profile)
        FIELD("flags", in.flags)
        FIELD("camera_count", in.camera_count)
        FIELD("chunk_count", in.chunk_count)
        FIELD("file_size", in.file_size)
        FIELD("tau_q14", in.tau_q14)
        FIELD("light_count", in.light_count)
        FIELD("triangle_count", in.triangle_count)
        FIELD("meta_count", in.meta_count)
#undef FIELD
        if (!strcmp(tok[0], "model") && n >= 5) {
            ptlf_model_info mi;
            checks++;
            if (ptlf_get_model(d, &mi) != PTLF_OK || mi.basis != num(tok[1]) ||
                mi.coef_count != num(tok[2]) || mi.horizon != num(tok[3]) ||
                mi.visibility != num(tok[4]))
                fail(vec, mode, "model%s: got basis %llu coef_count %llu", "",
                     mi.basis, mi.coef_count);
            continue;
        }
        if (!strcmp(tok[0], "vdir") && n >= 3) {
            ptlf_model_info mi;
            checks++;
            if (ptlf_get_model(d, &mi) != PTLF_OK ||
                mi.direction_count != num(tok[1]) ||
                mi.vdir_triangle_count != num(tok[2]))
                fail(vec, mode, "vdir%s: got %llu %llu", "", mi.direction_count,
                     mi.vdir_triangle_count);
            continue;
        }
        if (!strcmp(tok[0], "version") && n >= 3) {
            checks++;
            if (in.version_major != num(tok[1]) ||
                in.version_minor != num(tok[2]))
                fail(vec, mode, "%sversion %llu.%llu", "", in.version_major,
                     in.version_minor);
        } else if (!strcmp(tok[0], "camera") && n >= 10) {
            ptlf_camera cam;
            uint32_t ci = (uint32_t)num(tok[1]);
            checks++;
            s = ptlf_get_camera(d, ci, &cam);
            if (s != PTLF_OK || cam.width != num(tok[3]) ||
                cam.height != num(tok[5]) || cam.projection != num(tok[7]) ||
                cam.extent_q16 != num(tok[9]))
                fail(vec, mode, "camera %s: record differs (%llu x %llu)",
                     tok[1], cam.width, cam.height);
        } else if (!strcmp(tok[0], "meta") && n >= 4) {
            /* meta KEY VALUELEN CRC, in file order */
            char key[256];
            uint8_t val[65536];
            uint32_t kl, vl, i, found = 0;
            checks++;
            for (i = 0; i < in.meta_count; i++) {
                if (ptlf_get_meta(d, i, key, sizeof key, val, sizeof val, &kl,
                                  &vl) == PTLF_OK &&
                    !strcmp(key, tok[1])) {
                    found = 1;
                    if (vl != num(tok[2]) ||
                        ptlf_crc32c(0, val, vl) != (uint32_t)num(tok[3]))
                        fail(vec, mode, "meta %s: value differs (len %llu)",
                             tok[1], vl, 0);
                }
            }
            if (!found)
                fail(vec, mode, "meta %s: missing", tok[1], 0, 0);
        } else if (!strcmp(tok[0], "plane") && n >= 7) {
            ptlf_chunk c;
            uint32_t ci = (uint32_t)num(tok[1]);
            uint8_t *buf;
            checks++;
            s = ptlf_find_chunk(d, ci, fourcc(tok[2]), &c);
            if (s != PTLF_OK) {
                fail(vec, mode, "plane %s: %s", tok[2], 0, 0);
                continue;
            }
            buf = malloc((size_t)c.raw_length + 1);
            s = ptlf_decode_chunk(d, &c, buf, (size_t)c.raw_length, 0);
            if (s != PTLF_OK || c.raw_length != num(tok[4]) ||
                ptlf_crc32c(0, buf, (size_t)c.raw_length) !=
                    (uint32_t)num(tok[6]))
                fail(vec, mode, "plane %s of camera %llu: crc 0x%08llx",
                     tok[2], ci, ptlf_crc32c(0, buf, (size_t)c.raw_length));
            free(buf);
        } else if (!strcmp(tok[0], "relight") && n >= 7) {
            ptlf_camera cam;
            ptlf_planes pl;
            ptlf_relight_setup rs;
            uint32_t ci = (uint32_t)num(tok[1]);
            int32_t l[3];
            size_t need;
            uint8_t *buf, *rgb;
            checks++;
            l[0] = (int32_t)strtol(tok[2], NULL, 10);
            l[1] = (int32_t)strtol(tok[3], NULL, 10);
            l[2] = (int32_t)strtol(tok[4], NULL, 10);
            if (ptlf_get_camera(d, ci, &cam) != PTLF_OK ||
                ptlf_camera_buffer_size(d, ci, &need) != PTLF_OK) {
                fail(vec, mode, "relight: camera %s", tok[1], 0, 0);
                continue;
            }
            buf = malloc(need + 1);
            rgb = malloc((size_t)cam.width * cam.height * 3);
            s = ptlf_decode_camera(d, ci, &pl, buf, need, 0);
            /* every profile through the decoder's entry point; profiles 1
             * and 2 also through the records-only one, same bytes */
            /* zeroed: the §9 prepare leaves the profile 3 fields alone */
            memset(&rs, 0, sizeof rs);
            if (s == PTLF_OK)
                s = ptlf_relight_prepare_camera(d, ci, l, &rs);
            if (s == PTLF_OK && in.profile != PTLF_PROFILE_LIGHT_FIELD_MODEL &&
                in.profile != PTLF_PROFILE_IMAGE_MODEL) {
                ptlf_relight_setup r2;
                memset(&r2, 0, sizeof r2);
                s = ptlf_relight_prepare(&cam, in.flags & PTLF_FLAG_HAS_BACK,
                                         in.tau_q14, l, &r2);
                if (s == PTLF_OK && memcmp(&r2, &rs, sizeof rs) != 0)
                    fail(vec, mode, "relight %s: the two prepares differ",
                         tok[1], 0, 0);
            }
            if (s == PTLF_OK)
                s = ptlf_relight_rows(&rs, &pl, 0, cam.height, PTLF_RGB888,
                                      rgb, (size_t)cam.width * 3);
            if (s != PTLF_OK)
                fail(vec, mode, "relight: %s", ptlf_status_name(s), 0, 0);
            else if (ptlf_crc32c(0, rgb, (size_t)cam.width * cam.height * 3) !=
                     (uint32_t)num(tok[6]))
                fail(vec, mode, "relight camera %s light %llu: crc 0x%08llx",
                     tok[1], (unsigned long long)checks,
                     ptlf_crc32c(0, rgb, (size_t)cam.width * cam.height * 3));
            else
                check_strips(vec, mode, &rs, &pl, rgb);
            free(buf);
            free(rgb);
        }
    }
    return 0;
}

static void run_vector(const char *dir, const char *name)
{
    char path[4096], expath[4096], line[512], want_status[64] = "",
         want_stage[64] = "", kind[64] = "", want_verify[64] = "",
         want_no_p3[64] = "", want_no_p4[64] = "";
    size_t size = 0;
    uint8_t *data;
    FILE *ex;
    int mode, skip = 0;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(expath, sizeof expath, "%.*s.expect",
             (int)(strlen(path) - strlen(".ptlf")), path);
    ex = fopen(expath, "r");
    if (!ex) {
        fail(name, "-", "%s: no .expect file", expath, 0, 0);
        return;
    }
    while (fgets(line, sizeof line, ex)) {
        char a[64], b[64];
        if (sscanf(line, "%63s %63s", a, b) != 2)
            continue;
        if (!strcmp(a, "expect"))
            snprintf(kind, sizeof kind, "%s", b);
        else if (!strcmp(a, "status"))
            snprintf(want_status, sizeof want_status, "%s", b);
        else if (!strcmp(a, "stage"))
            snprintf(want_stage, sizeof want_stage, "%s", b);
        else if (!strcmp(a, "verify_status"))
            snprintf(want_verify, sizeof want_verify, "%s", b);
        else if (!strcmp(a, "status_without_profile3"))
            snprintf(want_no_p3, sizeof want_no_p3, "%s", b);
        else if (!strcmp(a, "status_without_profile4"))
            snprintf(want_no_p4, sizeof want_no_p4, "%s", b);
    }
    if (!want_verify[0])
        snprintf(want_verify, sizeof want_verify, "%s", want_status);
    data = read_all(path, &size);
    if (!data) {
        fail(name, "-", "%s: unreadable", path, 0, 0);
        fclose(ex);
        return;
    }
    for (mode = 0; mode < 2; mode++) {
        const char *mname = mode ? "reader" : "memory";
        ptlf_limits lim;
        ptlf_decoder d;
        void *ws;
        size_t wsn;
        src sr = {data, size};
        ptlf_status s;
        const char *stage = "open";
        ptlf_limits_default(&lim);
        if (mode)
            lim.io_block = 512;
        wsn = ptlf_workspace_size(&lim);
        ws = aligned_alloc(64, (wsn + 63) & ~(size_t)63);
        if (mode)
            s = ptlf_open_reader(&d, read_cb, &sr, size, &lim, ws, wsn);
        else
            s = ptlf_open_memory(&d, data, size, &lim, ws, wsn);
        if (want_no_p4[0] && !PTLF_OPENS_PROFILE_IMAGE) {
            /* A profile 4 file, and this runtime does not open profile 4
             * (spec 1.2 R10a): the vector's status_without_profile4. */
            checks++;
            if (strcmp(ptlf_status_name(s), want_no_p4) != 0) {
                char got[300];
                snprintf(got, sizeof got, "open without profile 4: %s "
                         "(expected %s)", ptlf_status_name(s), want_no_p4);
                fail(name, mname, "%s", got, 0, 0);
            }
            p4_refused++;
        } else if (want_no_p3[0] && !PTLF_OPENS_PROFILE_MODEL) {
            /* A profile 3 file, and this runtime does not open profile 3:
             * spec R10a, the vector's status_without_profile3 on open
             * (whatever its result with the feature). */
            checks++;
            if (strcmp(ptlf_status_name(s), want_no_p3) != 0) {
                char got[300];
                snprintf(got, sizeof got, "open without profile 3: %s "
                         "(expected %s)", ptlf_status_name(s), want_no_p3);
                fail(name, mname, "%s", got, 0, 0);
            }
            p3_refused++;
        } else if (!strcmp(kind, "valid")) {
            checks++;
            if (s != PTLF_OK)
                fail(name, mname, "open: %s", ptlf_status_name(s), 0, 0);
            else if (check_valid(name, mname, &d, ex, data, size))
                skip = 1;
        } else {
            if (s == PTLF_OK) {
                stage = "decode";
                s = decode_all(&d);
            }
            if (s == PTLF_OK) {
                stage = "verify";
                s = ptlf_verify(&d);
            }
            if (skip_no_zstd(s, data, size)) {
                skip = 1;
                free(ws);
                continue;
            }
            checks++;
            if (s == PTLF_OK)
            {
                char want[160];
                snprintf(want, sizeof want, "%s at %s", want_status, want_stage);
                fail(name, mname, "accepted; expected %s", want, 0, 0);
            }
            else if (strcmp(ptlf_status_name(s), want_status) != 0 ||
                     strcmp(stage, want_stage) != 0) {
                char got[300];
                snprintf(got, sizeof got, "%s at %s (expected %s at %s)",
                         ptlf_status_name(s), stage, want_status, want_stage);
                fail(name, mname, "%s", got, 0, 0);
            }
            if (strcmp(want_stage, "open") != 0) {
                /* A whole-file check on a fresh open (errors are sticky):
                 * verify's three passes of spec §10, the third being the
                 * decode of every per-camera chunk. */
                ptlf_decoder v;
                checks++;
                s = mode ? ptlf_open_reader(&v, read_cb, &sr, size, &lim, ws, wsn)
                         : ptlf_open_memory(&v, data, size, &lim, ws, wsn);
                if (s == PTLF_OK)
                    s = ptlf_verify(&v);
                if (s == PTLF_OK)
                    s = decode_all(&v);
                if (strcmp(ptlf_status_name(s), want_verify) != 0) {
                    char got[300];
                    snprintf(got, sizeof got, "verify of a fresh open: %s "
                             "(expected %s)", ptlf_status_name(s), want_verify);
                    fail(name, mname, "%s", got, 0, 0);
                }
            }
        }
        free(ws);
    }
    if (skip) {
        skipped++;
        printf("SKIP %s (needs zstd)\n", name);
    }
    free(data);
    fclose(ex);
}

static int run_dir(const char *root, const char *sub)
{
    char dir[4096];
    struct dirent **list;
    int n, i, count = 0;
    snprintf(dir, sizeof dir, "%s/%s", root, sub);
    n = scandir(dir, &list, NULL, alphasort);
    if (n < 0) {
        fprintf(stderr, "conformance: cannot read %s\n", dir);
        failures++;
        return 0;
    }
    for (i = 0; i < n; i++) {
        size_t l = strlen(list[i]->d_name);
        if (l > 5 && !strcmp(list[i]->d_name + l - 5, ".ptlf")) {
            run_vector(dir, list[i]->d_name);
            count++;
        }
        free(list[i]);
    }
    free(list);
    return count;
}

int main(int argc, char **argv)
{
    const char *root = argc > 1 ? argv[1] : "tests/conformance";
    int valid = run_dir(root, "valid");
    int invalid = run_dir(root, "invalid");
    printf("conformance: %d valid and %d invalid vectors, %d checks\n", valid,
           invalid, checks);
    if (p4_refused)
        printf("conformance: %d runs of profile 4 vectors checked as a decoder "
               "without profile 4 (R10a: PTLF_OPENS_PROFILE_IMAGE is 0)\n",
               p4_refused);
    if (p3_refused)
        printf("conformance: %d runs of profile 3 vectors checked as a decoder "
               "without profile 3 (R10a: PTLF_OPENS_PROFILE_MODEL is 0)\n",
               p3_refused);
    else
        printf("conformance: profile 3 vectors checked with their real "
               "statuses and relights (PTLF_OPENS_PROFILE_MODEL is 1)\n");
    if (valid < 8 || invalid < 15) {
        fprintf(stderr, "conformance: too few vectors\n");
        failures++;
    }
    if (skipped)
        printf("%d passed, %d failed, %d skipped\n", checks - failures,
               failures, skipped);
    else
        printf("%d passed, %d failed\n", checks - failures, failures);
    return failures ? 1 : 0;
}
