/*
 * test_acquire_bad_input.c - every bad input of an acquisition gives a
 * clear message, a non-zero exit and no output file (and no temporary file
 * left beside it): unreadable and non-mesh files, a mesh without UVs and
 * no --uv, degenerate geometry, a texture of the wrong kind, too few lights
 * per hemisphere, an unwritable destination, a disk that fills up while
 * writing. Library calls and, where build/ptlf exists (make test runs from
 * the top directory), the `ptlf encode` command line.
 */
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "png_out.h"
#include "test_acquire_support.h"

static char dir[256];

static void dpath(char *out, size_t cap, const char *name)
{
    snprintf(out, cap, "%s/%s", dir, name);
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* Files in dir other than the ones named (NULL-terminated). */
static int stray_files(const char *const *keep)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(d);
    while ((e = readdir(d))) {
        const char *const *k;
        int kept = 0;
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        for (k = keep; *k; k++)
            if (!strcmp(e->d_name, *k))
                kept = 1;
        if (!kept) {
            printf("    stray file: %s\n", e->d_name);
            n++;
        }
    }
    closedir(d);
    return n;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int setup(void **state)
{
    char p[300];
    uint8_t rgb[4 * 4 * 3] = {0};
    char err[256];
    (void)state;
    ta_env();
    snprintf(dir, sizeof dir, "/tmp/ptlf-test-%d-badinput", (int)getpid());
    mkdir(dir, 0755);
    dpath(p, sizeof p, "no_uv.obj");
    write_text(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                  "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    dpath(p, sizeof p, "nan.obj");
    write_text(p, "v 0 0 0\nv 1 0 0\nv nan 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                  "f 1/1 2/2 3/3\n");
    dpath(p, sizeof p, "flat.obj");
    write_text(p, "v 0 0 0\nv 1 0 0\nv 2 0 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                  "f 1/1 2/2 3/3\n");
    dpath(p, sizeof p, "image.png");
    assert_int_equal(png_write_rgb(p, rgb, 4, 4, err, sizeof err), 0);
    dpath(p, sizeof p, "front.lights");
    write_text(p, "# every light in front of the camera\n"
                  "0 0 1\n0.5 0 1\n-0.5 0 1\n0 0.5 1\n0 -0.5 1\n0.5 0.5 1\n"
                  "-0.5 -0.5 1\n0.5 -0.5 1\n-0.5 0.5 1\n");
    return 0;
}

static int teardown(void **state)
{
    static const char *names[] = {"no_uv.obj", "nan.obj", "flat.obj",
                                  "image.png", "front.lights", "lf.ptlf",
                                  "precious.ptlf", "stderr.txt", NULL};
    char p[300];
    int i;
    (void)state;
    for (i = 0; names[i]; i++) {
        dpath(p, sizeof p, names[i]);
        unlink(p);
    }
    rmdir(dir);
    return 0;
}

static int small_acquire2(const char *out, const double (*lights)[3],
                          uint32_t nl, int part, char *err, size_t cap)
{
    mesh m;
    material mat;
    acquire_config cfg;
    acquire_stats st;
    int rc;
    if (mesh_builtin_scene(&m, err, cap) || material_procedural(16, &mat, err, cap))
        return -2;
    acquire_config_default(&cfg);
    cfg.cameras = 12;
    cfg.lights = 12;
    cfg.size = 48;
    cfg.threads = 2;
    cfg.light_list = lights;
    cfg.light_list_count = nl;
    if (part) { /* part 1 of 3: cameras 4..7 */
        cfg.part_first = 4;
        cfg.part_end = 8;
        cfg.part_index = 1;
        cfg.part_count = 3;
    }
    rc = acquire_run(&m, &mat, &cfg, out, &st, err, cap);
    mesh_free(&m);
    material_free(&mat);
    return rc;
}

/* Every acquisition of this program runs in a child process, so that this
 * process never holds a GL context: llvmpipe's threads do not survive
 * fork(), and a child of a process that had a context can hang creating
 * its own. The child's message comes back through a pipe. */
static int acquire_in_child(const char *out, const double (*lights)[3],
                            uint32_t nl, int fsize_limit, int part,
                            char *err, size_t cap)
{
    int fds[2], status = 0;
    pid_t pid;
    if (pipe(fds) != 0)
        return -1;
    fflush(NULL);
    pid = fork();
    if (pid == 0) {
        char msg[2048] = "";
        int rc;
        close(fds[0]);
        alarm(120); /* never hang a test run */
        if (fsize_limit) {
            struct rlimit rl;
            rl.rlim_cur = rl.rlim_max = (rlim_t)fsize_limit;
            signal(SIGXFSZ, SIG_IGN);
            setrlimit(RLIMIT_FSIZE, &rl);
        }
        rc = small_acquire2(out, lights, nl, part, msg, sizeof msg);
        if (write(fds[1], msg, strlen(msg) + 1) < 0)
            rc = -3;
        _exit(rc == 0 ? 0 : 1);
    }
    close(fds[1]);
    if (pid < 0) {
        close(fds[0]);
        return -1;
    }
    if (err && cap) {
        ssize_t n = read(fds[0], err, cap - 1);
        err[n > 0 ? n : 0] = 0;
    }
    close(fds[0]);
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? (WEXITSTATUS(status) ? -1 : 0) : -2;
}

static int small_acquire(const char *out, const double (*lights)[3],
                         uint32_t nl, char *err, size_t cap)
{
    return acquire_in_child(out, lights, nl, 0, 0, err, cap);
}

/* 1 when the child's acquisition failed, 0 when it succeeded. */
static int small_acquire_child(const char *out, int fsize_limit, int part)
{
    char err[2048];
    int rc = acquire_in_child(out, NULL, 0, fsize_limit, part, err,
                              sizeof err);
    if (rc == -1)
        printf("  acquisition failed%s: %s\n",
               part ? " (a part)" : "", err);
    return rc == -1 ? 1 : rc == 0 ? 0 : -1;
}

static void test_too_few_lights(void **state)
{
    static const double front[9][3] = {{0, 0, 1},   {0.5, 0, 1},  {-0.5, 0, 1},
                                       {0, 0.5, 1}, {0, -0.5, 1}, {0.5, 0.5, 1},
                                       {-0.5, -0.5, 1}, {0.5, -0.5, 1}, {-0.5, 0.5, 1}};
    char out[300], err[2048];
    static const char *keep[] = {"no_uv.obj", "nan.obj", "flat.obj",
                                 "image.png", "front.lights", NULL};
    (void)state;
    dpath(out, sizeof out, "out.ptlf");
    assert_int_equal(small_acquire(out, front, 9, err, sizeof err), -1);
    printf("  too few lights: %s\n", err);
    assert_non_null(strstr(err, "too few lights per hemisphere"));
    assert_false(exists(out));
    assert_int_equal(stray_files(keep), 0);
}

static void test_wrong_texture(void **state)
{
    material mat;
    char p[300], err[2048];
    (void)state;
    dpath(p, sizeof p, "image.png");
    assert_int_equal(material_load(p, &mat, err, sizeof err), -1);
    printf("  PNG as texture: %s\n", err);
    assert_non_null(strstr(err, "not a PTM texture"));
    dpath(p, sizeof p, "no_uv.obj");
    assert_int_equal(material_load(p, &mat, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a PTM texture"));
    /* a light field is a .ptlf, but not a texture */
    dpath(p, sizeof p, "lf.ptlf");
    assert_int_equal(small_acquire_child(p, 0, 0), 0);
    assert_int_equal(material_load(p, &mat, err, sizeof err), -1);
    printf("  light field as texture: %s\n", err);
    assert_non_null(strstr(err, "light field, not a 2D PTM"));
    assert_int_equal(material_load("/nonexistent.ptm", &mat, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

/* A disk that fills up: the file size limit makes the writes fail the way
 * ENOSPC would; the destination keeps its old content and nothing else
 * stays in the directory. */
static void test_full_disk(void **state)
{
    char out[300], err[2048];
    static const char *keep[] = {"no_uv.obj", "nan.obj", "flat.obj",
                                 "image.png", "front.lights", "lf.ptlf",
                                 "precious.ptlf", NULL};
    size_t n;
    uint8_t *data;
    (void)state;
    (void)err;
    dpath(out, sizeof out, "precious.ptlf");
    write_text(out, "precious");
    /* 40 kB: the container runs out of room, whole or as a part */
    assert_int_equal(small_acquire_child(out, 40000, 0), 1);
    assert_int_equal(small_acquire_child(out, 40000, 1), 1);
    data = ts_read_file(out, &n);
    assert_non_null(data);
    assert_int_equal(n, 8);
    assert_memory_equal(data, "precious", 8);
    free(data);
    assert_int_equal(stray_files(keep), 0);
}

static void test_unwritable_destination(void **state)
{
    char err[2048];
    (void)state;
    assert_int_equal(small_acquire("/nonexistent-dir/out.ptlf", NULL, 0, err,
                                   sizeof err), -1);
    printf("  unwritable: %s\n", err);
    assert_non_null(strstr(err, "cannot write into"));
}

/* The command line: exit 1 (bad input) with a message, no output. */
static int run_cli(const char *const *args, char *msgbuf, size_t cap)
{
    char errpath[300];
    pid_t pid;
    int status = 0;
    dpath(errpath, sizeof errpath, "stderr.txt");
    pid = fork();
    if (pid == 0) {
        int fd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        alarm(120);
        dup2(fd, 2);
        execv("build/ptlf", (char *const *)args);
        _exit(127);
    }
    waitpid(pid, &status, 0);
    {
        size_t n;
        uint8_t *d = ts_read_file(errpath, &n);
        size_t k = n < cap - 1 ? n : cap - 1;
        memcpy(msgbuf, d ? (char *)d : "", d ? k : 0);
        msgbuf[d ? k : 0] = 0;
        free(d);
    }
    unlink(errpath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void test_cli(void **state)
{
    char out[300], no_uv[300], nan[300], flat[300], png[300], lights[300],
        lf[300], m[4096];
    static const char *keep[] = {"no_uv.obj", "nan.obj", "flat.obj",
                                 "image.png", "front.lights", "lf.ptlf",
                                 "precious.ptlf", NULL};
    struct {
        const char *what, *expect;
        const char *args[16];
    } cases[9];
    int i, n = 0;
    (void)state;
    if (access("build/ptlf", X_OK) != 0) {
        printf("  (skipped: build/ptlf not found from %s)\n", getcwd(m, sizeof m));
        return;
    }
    dpath(out, sizeof out, "out.ptlf");
    dpath(no_uv, sizeof no_uv, "no_uv.obj");
    dpath(nan, sizeof nan, "nan.obj");
    dpath(flat, sizeof flat, "flat.obj");
    dpath(png, sizeof png, "image.png");
    dpath(lights, sizeof lights, "front.lights");
    dpath(lf, sizeof lf, "lf.ptlf");
#define CASE(w, e, ...)                                                        \
    do {                                                                       \
        const char *a_[] = {"build/ptlf", "encode", __VA_ARGS__, "-q",         \
                            "--cameras", "12", "--lights", "12", "--size",     \
                            "32", "-o", out, NULL};                            \
        cases[n].what = w;                                                     \
        cases[n].expect = e;                                                   \
        memcpy(cases[n].args, a_, sizeof a_);                                  \
        n++;                                                                   \
    } while (0)
    CASE("missing mesh", "cannot open", "/nonexistent/mesh.drc");
    CASE("not a mesh", "not a readable mesh", png);
    CASE("no UVs", "--uv", no_uv);
    CASE("NaN vertex", "non-finite", nan);
    CASE("zero area", "zero area", flat);
    CASE("PNG as texture", "not a PTM texture", "builtin", "--ptm", png);
    CASE("light field as texture", "light field", "builtin", "--ptm", lf);
    CASE("too few lights", "too few lights per hemisphere", "builtin",
         "--lights-file", lights);
#undef CASE
    for (i = 0; i < n; i++) {
        int rc = run_cli(cases[i].args, m, sizeof m);
        char *nl = strchr(m, '\n');
        if (nl)
            *nl = 0;
        printf("  ptlf encode, %s: exit %d: %s\n", cases[i].what, rc, m);
        assert_int_equal(rc, 1);
        assert_non_null(strstr(m, cases[i].expect));
        assert_false(exists(out));
    }
    assert_int_equal(stray_files(keep), 0);
    {
        const char *usage[] = {"build/ptlf", "encode", "--cameras", "13", "-o",
                               out, NULL};
        assert_int_equal(run_cli(usage, m, sizeof m), 2);
        assert_false(exists(out));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_too_few_lights),
        cmocka_unit_test(test_wrong_texture),
        cmocka_unit_test(test_full_disk),
        cmocka_unit_test(test_unwritable_destination),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
