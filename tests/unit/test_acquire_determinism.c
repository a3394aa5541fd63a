/*
 * test_acquire_determinism.c - the same input gives the same bytes:
 * acquisitions in separate processes (llvmpipe reads its thread count once
 * per process), with the same and with different thread counts (1, 2,
 * also for the CPU fit), and three parts (--part K/3) merged against the
 * one-run file (ptlf merge: byte-identical).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "test_acquire_support.h"
#include "merge.h"

/* Acquire in a child process; returns its exit status. */
static int acquire_child(const char *path, int threads, int part)
{
    pid_t pid = fork();
    int status = 0;
    if (pid == 0) {
        mesh m;
        material mat;
        acquire_config cfg;
        acquire_stats st;
        char err[2048];
        unsetenv("LP_NUM_THREADS");
        ta_env();
        if (mesh_builtin_scene(&m, err, sizeof err) ||
            material_procedural(64, &mat, err, sizeof err))
            _exit(3);
        acquire_config_default(&cfg);
        cfg.cameras = 12;
        cfg.lights = 12;
        cfg.size = 64;
        cfg.threads = threads;
        if (part) { /* part K/3 for part = K + 1 */
            cfg.part_index = (uint32_t)part - 1;
            cfg.part_count = 3;
            cfg.part_first = cfg.part_index * 4;
            cfg.part_end = cfg.part_first + 4;
        }
        if (acquire_run(&m, &mat, &cfg, path, &st, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            _exit(1);
        }
        _exit(0);
    }
    if (pid < 0)
        return -1;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int same_file(const char *a, const char *b)
{
    size_t na, nb;
    uint8_t *x = ts_read_file(a, &na), *y = ts_read_file(b, &nb);
    int same = x && y && na == nb && !memcmp(x, y, na);
    free(x);
    free(y);
    return same;
}

static void test_same_bytes(void **state)
{
    char a[256], b[256], c[256], d[256], part[3][256], err[2048];
    const char *parts[3] = {part[2], part[0], part[1]}; /* any order */
    merge_stats ms;
    int same13, k;
    (void)state;
    ts_temp_path(a, sizeof a, "det-a");
    ts_temp_path(b, sizeof b, "det-b");
    ts_temp_path(c, sizeof c, "det-c");
    ts_temp_path(d, sizeof d, "det-d");
    assert_int_equal(acquire_child(a, 2, 0), 0);
    assert_int_equal(acquire_child(b, 2, 0), 0);
    assert_int_equal(acquire_child(c, 1, 0), 0);
    for (k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "det-part%d", k);
        ts_temp_path(part[k], sizeof part[k], name);
        /* parts with different thread counts, as on different machines */
        assert_int_equal(acquire_child(part[k], 1 + (k & 1), k + 1), 0);
    }
    assert_int_equal(ptlf_merge(parts, 3, d, &ms, err, sizeof err), 0);
    assert_true(same_file(a, b)); /* same thread count: same bytes */
    assert_true(same_file(a, d)); /* three parts merged: the same bytes */
    same13 = same_file(a, c);
    printf("  2 threads twice: identical; 3 parts merged: identical; 1 "
           "thread vs 2 threads: %s\n", same13 ? "identical" : "different");
    /* llvmpipe's per-pixel work does not depend on how its tiles are
     * shared out, and the CPU fit is per pixel, so on Mesa 22.3 the bytes
     * do not depend on --threads either (the metadata leaves the thread
     * count out for this reason) */
    assert_true(same13);
    for (k = 0; k < 3; k++)
        unlink(part[k]);
    unlink(a);
    unlink(b);
    unlink(c);
    unlink(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
