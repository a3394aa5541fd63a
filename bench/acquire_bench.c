/*
 * acquire_bench.c - `make bench-acquire`: the acquisition of the built-in
 * scene (torus with the brick-relief PTM, acquire.h), timed by stage, its
 * size and its peak memory.
 *
 *   - 12 cameras x 12 lights and 42 x 42 at 512x512 (the paper's Table 1
 *     parametrisations): seconds for render (OpenGL, llvmpipe), fit (CPU),
 *     quantise, compress (the writer's zstd, see below), write; bytes per camera-pixel;
 *   - peak memory (getrusage ru_maxrss of a child process per run) for 12,
 *     42 and 162 cameras at 256x256 with 12 lights: flat in the camera
 *     count.
 * Each run is its own process (llvmpipe's thread count and ru_maxrss are
 * per process). Stage times are busy times: a camera's fit, quantisation
 * and compression run while the next camera renders, so they overlap the
 * render time and the stages add up to more than the total. The writer compresses and writes in one call, so the
 * write share is measured separately: the same number of bytes written
 * and fsync'ed to a scratch file in the same directory; compress is the
 * rest of the writer's time.
 *
 * Targets: 42x42 at 512 in under 60 s, under 3 bytes per camera-pixel,
 * peak memory under 1 GiB. The machine may be shared: the load average is
 * printed with every run.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "acquire.h"
#include "render_mesh.h"

typedef struct result {
    acquire_stats st;
    long maxrss_kb;
    double material_s, write_s;
    int ok;
} result;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double loadavg(void)
{
    double l = -1;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = -1;
        fclose(f);
    }
    return l;
}

/* Time to write and fsync n bytes into dir. */
static double write_cost(const char *dir, uint64_t n)
{
    char path[512];
    static char buf[1 << 20];
    double t0;
    int fd;
    snprintf(path, sizeof path, "%s/.bench-write-XXXXXX", dir);
    fd = mkstemp(path);
    if (fd < 0)
        return 0;
    unlink(path);
    memset(buf, 0x5a, sizeof buf);
    t0 = now();
    while (n) {
        size_t k = n < sizeof buf ? (size_t)n : sizeof buf;
        if (write(fd, buf, k) != (ssize_t)k)
            break;
        n -= k;
    }
    fsync(fd);
    close(fd);
    return now() - t0;
}

static int run(uint32_t cams, uint32_t lights, uint32_t size, int threads,
               const char *dir, result *res)
{
    int pipefd[2], status;
    pid_t pid;
    memset(res, 0, sizeof *res);
    if (pipe(pipefd))
        return -1;
    pid = fork();
    if (pid == 0) {
        mesh m;
        material mat;
        acquire_config cfg;
        result r;
        struct rusage ru;
        char err[2048], path[512];
        double t0 = now();
        close(pipefd[0]);
        memset(&r, 0, sizeof r);
        if (mesh_builtin_scene(&m, err, sizeof err) ||
            material_procedural(256, &mat, err, sizeof err)) {
            fprintf(stderr, "acquire_bench: %s\n", err);
            _exit(1);
        }
        r.material_s = now() - t0;
        acquire_config_default(&cfg);
        /* the paper's model, as the README's table (the paper's Table 1);
         * QUAD9's extra visibility passes are mesh_budget's "encode" */
        cfg.model.kind = MODEL_PAPER;
        cfg.cameras = cams;
        cfg.lights = lights;
        cfg.size = size;
        cfg.threads = threads;
        cfg.zstd_level = 6; /* the `ptlf encode` default */
        snprintf(path, sizeof path, "%s/bench-%u-%u-%u.ptlf", dir, cams, lights,
                 size);
        if (acquire_run(&m, &mat, &cfg, path, &r.st, err, sizeof err)) {
            fprintf(stderr, "acquire_bench: %s\n", err);
            _exit(1);
        }
        unlink(path);
        getrusage(RUSAGE_SELF, &ru);
        r.maxrss_kb = ru.ru_maxrss;
        r.ok = 1;
        if (write(pipefd[1], &r, sizeof r) != (ssize_t)sizeof r)
            _exit(1);
        _exit(0);
    }
    close(pipefd[1]);
    if (pid < 0 || read(pipefd[0], res, sizeof *res) != (ssize_t)sizeof *res) {
        close(pipefd[0]);
        if (pid > 0)
            waitpid(pid, &status, 0);
        return -1;
    }
    close(pipefd[0]);
    waitpid(pid, &status, 0);
    res->write_s = write_cost(dir, res->st.file_size) + res->st.t_finish;
    return res->ok ? 0 : -1;
}

static void report(const char *name, const result *r)
{
    const acquire_stats *s = &r->st;
    double compress = s->t_writer + s->t_finish - r->write_s;
    if (compress < 0)
        compress = 0;
    printf("%-16s %6.1f s  render %5.1f  fit %4.1f  quantise %4.2f  "
           "compress %4.1f  write %4.2f  | %.3f bytes/camera-pixel (%llu "
           "bytes) | peak %ld MiB | load %.1f\n",
           name, s->seconds, s->t_render, s->t_fit, s->t_quant, compress,
           r->write_s, (double)s->file_size / (double)s->pixels,
           (unsigned long long)s->file_size, r->maxrss_kb / 1024, loadavg());
}

int main(int argc, char **argv)
{
    const char *dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    int threads = ncpu < 1 ? 1 : (ncpu > 8 ? 8 : (int)ncpu), fails = 0;
    result r12, r42, m[3];
    static const uint32_t mc[3] = {12, 42, 162};
    int i, quick = argc > 1 && !strcmp(argv[1], "--quick");
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    printf("acquisition of the built-in scene (torus, 16384 triangles, "
           "brick-relief PTM 256x256), %d threads, zstd 6, load %.1f\n"
           "(stage times are busy times; fit, quantise and compress overlap "
           "the next camera's render)\n",
           threads, loadavg());
    if (run(12, 12, 512, threads, dir, &r12) != 0)
        return 1;
    report("12x12 @512", &r12);
    if (!quick) {
        if (run(42, 42, 512, threads, dir, &r42) != 0)
            return 1;
        report("42x42 @512", &r42);
    }
    printf("peak memory against the camera count (12 lights, 256x256):\n");
    for (i = 0; i < (quick ? 2 : 3); i++) {
        char name[32];
        if (run(mc[i], 12, 256, threads, dir, &m[i]) != 0)
            return 1;
        snprintf(name, sizeof name, "%ux12 @256", mc[i]);
        report(name, &m[i]);
    }
    if (!quick) {
        double bpp = (double)r42.st.file_size / (double)r42.st.pixels;
        long peak = r42.maxrss_kb;
        for (i = 0; i < 3; i++)
            if (m[i].maxrss_kb > peak)
                peak = m[i].maxrss_kb;
        printf("targets: 42x42 at 512 in %.1f s (< 60: %s), %.3f bytes per "
               "camera-pixel (< 3: %s), peak %ld MiB (< 1024: %s), peak at "
               "162 cameras / at 12: %.2f\n",
               r42.st.seconds, r42.st.seconds < 60 ? "yes" : "NO", bpp,
               bpp < 3 ? "yes" : "NO", peak / 1024, peak < 1024 * 1024 ? "yes" : "NO",
               (double)m[2].maxrss_kb / (double)m[0].maxrss_kb);
        fails = (r42.st.seconds >= 60) + (bpp >= 3) + (peak >= 1024 * 1024);
        if (r42.st.seconds >= 60 && loadavg() > 1.5)
            printf("(the machine is busy: load %.1f)\n", loadavg());
    }
    return fails ? 2 : 0;
}
