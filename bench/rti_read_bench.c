/*
 * rti_read_bench.c - `make bench-rti`: read speed of the source-format
 * readers (encoder/rti) on the shared data: vase.rti and the four relight
 * folders; best of N reads (the machines are shared), MB/s of the bytes on
 * disk, the size in memory, and the relight writer's time and output size.
 *
 *   rti_read_bench [SHARED_DIR] [N]
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "relight_dir.h"
#include "rti_file.h"

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* Bytes of a file, or of the regular files of a folder. */
static size_t disk_bytes(const char *path)
{
    struct stat st;
    DIR *d;
    struct dirent *e;
    size_t n = 0;
    char p[1024];
    if (stat(path, &st) != 0)
        return 0;
    if (!S_ISDIR(st.st_mode))
        return (size_t)st.st_size;
    if (!(d = opendir(path)))
        return 0;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.') {
            snprintf(p, sizeof p, "%s/%s", path, e->d_name);
            if (stat(p, &st) == 0 && S_ISREG(st.st_mode))
                n += (size_t)st.st_size;
        }
    closedir(d);
    return n;
}

static void rm_dir(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[1024];
    if (!d)
        return;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.') {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    closedir(d);
    rmdir(dir);
}

int main(int argc, char **argv)
{
    const char *root = argc > 1 ? argv[1] : "../shared";
    int reps = argc > 2 ? atoi(argv[2]) : 5, r, k, rc = 0;
    static const char *const inputs[] = {"rti/vase.rti", "relight/ptm",
                                         "relight/lptm", "relight/hsh",
                                         "relight/rbf27"};
    printf("%-16s %-14s %9s %9s %8s %9s %10s %9s\n", "input", "kind",
           "disk B", "planes B", "read ms", "MB/s", "write ms", "out B");
    for (k = 0; k < 5; k++) {
        char path[600], out[64], err[1024];
        rti_image im;
        double best = 1e9, wt;
        size_t disk;
        int is_rti = k == 0;
        snprintf(path, sizeof path, "%s/data/%s", root, inputs[k]);
        if (access(path, R_OK) != 0) {
            printf("%-16s absent, skipped\n", inputs[k]);
            continue;
        }
        disk = disk_bytes(path);
        for (r = 0; r < reps; r++) {
            double t0 = seconds();
            int ok = is_rti ? rti_file_read(path, &im, err, sizeof err)
                            : relight_dir_read(path, &im, err, sizeof err);
            double t = seconds() - t0;
            if (ok != 0) {
                fprintf(stderr, "%s\n", err);
                return 1;
            }
            if (t < best)
                best = t;
            if (r + 1 < reps)
                rti_image_free(&im);
        }
        snprintf(out, sizeof out, "/tmp/rti-bench-%d", (int)getpid());
        rm_dir(out);
        wt = seconds();
        if (relight_dir_write(out, &im, 95, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = 1;
        }
        wt = seconds() - wt;
        {
            char kind[32];
            snprintf(kind, sizeof kind, "%s/%s", rti_basis_name(im.basis),
                     rti_colour_name(im.colour));
            printf("%-16s %-14s %9zu %9zu %8.2f %9.1f %10.2f %9zu\n",
                   inputs[k], kind, disk,
                   (size_t)im.nplanes * im.width * im.height, best * 1e3,
                   disk / best / 1e6, wt * 1e3, disk_bytes(out));
        }
        rm_dir(out);
        rti_image_free(&im);
    }
    return rc;
}
