/*
 * replay_main.c - run a libFuzzer target without libFuzzer.
 *
 *   replay [-k] [-v] PATH...
 *
 * Calls LLVMFuzzerTestOneInput once on every file named (directories are
 * walked recursively, in sorted order) and ends with
 * "replay: N files, F failures". Without -k the inputs run in this process
 * and the first sanitizer report or abort ends it (a sanitizer's death
 * callback names the input first). With -k each input runs in a child
 * process, failures are counted and the exit status is 1 if any.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Present when linked with a sanitizer runtime (gcc or clang). */
extern void __sanitizer_set_death_callback(void (*callback)(void))
    __attribute__((weak));

static void on_death(void)
{
    fprintf(stderr, "==replay== failing input: %s\n",
            fz_current_input ? fz_current_input : "?");
}

typedef struct list {
    char **v;
    size_t n, cap;
} list;

static void push(list *l, const char *s)
{
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 64;
        l->v = (char **)realloc(l->v, l->cap * sizeof *l->v);
        if (!l->v) {
            perror("replay");
            exit(2);
        }
    }
    l->v[l->n] = strdup(s);
    if (!l->v[l->n]) {
        perror("replay");
        exit(2);
    }
    l->n++;
}

static int cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Collect regular files under path. Returns -1 when path is unreadable. */
static int collect(const char *path, list *out)
{
    struct stat st;
    DIR *d;
    struct dirent *e;
    list sub = {0, 0, 0};
    size_t i;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        push(out, path);
        return 0;
    }
    d = opendir(path);
    if (!d) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        size_t len;
        char *p;
        if (e->d_name[0] == '.')
            continue; /* ., .., hidden files (.gitkeep) */
        len = strlen(path) + strlen(e->d_name) + 2;
        p = (char *)malloc(len);
        if (!p) {
            perror("replay");
            exit(2);
        }
        snprintf(p, len, "%s/%s", path, e->d_name);
        push(&sub, p);
        free(p);
    }
    closedir(d);
    if (sub.n)
        qsort(sub.v, sub.n, sizeof *sub.v, cmp);
    for (i = 0; i < sub.n; i++) {
        /* Inside directories, skip what is not an input: READMEs, the
         * conformance .expect files, scripts, dictionaries. */
        const char *dot = strrchr(strrchr(sub.v[i], '/') + 1, '.');
        struct stat s2;
        int skip = dot && stat(sub.v[i], &s2) == 0 && !S_ISDIR(s2.st_mode) &&
                   (strcmp(dot, ".md") == 0 || strcmp(dot, ".expect") == 0 ||
                    strcmp(dot, ".py") == 0 || strcmp(dot, ".dict") == 0);
        if (!skip)
            collect(sub.v[i], out);
        free(sub.v[i]);
    }
    free(sub.v);
    return 0;
}

static int read_file(const char *path, uint8_t **data, size_t *size)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf = NULL;
    size_t n = 0, cap = 0;
    if (!f)
        return -1;
    for (;;) {
        size_t got;
        if (n == cap) {
            uint8_t *t;
            cap = cap ? 2 * cap : 65536;
            t = (uint8_t *)realloc(buf, cap);
            if (!t) {
                free(buf);
                fclose(f);
                return -1;
            }
            buf = t;
        }
        got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    *data = buf;
    *size = n;
    return 0;
}

static int run_one(const char *path, int verbose)
{
    uint8_t *data = NULL, *exact;
    size_t size = 0;
    if (read_file(path, &data, &size) != 0) {
        fprintf(stderr, "replay: cannot read %s\n", path);
        return 1;
    }
    /* An exactly-sized copy, as libFuzzer passes it. */
    exact = (uint8_t *)malloc(size ? size : 1);
    if (!exact) {
        free(data);
        return 1;
    }
    if (size)
        memcpy(exact, data, size);
    free(data);
    fz_current_input = path;
    if (verbose)
        fprintf(stderr, "replay: %s (%zu bytes)\n", path, size);
    LLVMFuzzerTestOneInput(exact, size);
    fz_current_input = NULL;
    free(exact);
    return 0;
}

int main(int argc, char **argv)
{
    list files = {0, 0, 0};
    int i, keep_going = 0, verbose = 0, bad_args = 0;
    size_t k, failures = 0;
    if (__sanitizer_set_death_callback)
        __sanitizer_set_death_callback(on_death);
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-k") == 0)
            keep_going = 1;
        else if (strcmp(argv[i], "-v") == 0)
            verbose = 1;
        else if (collect(argv[i], &files) != 0)
            bad_args = 1;
    }
    if (argc < 2) {
        fprintf(stderr, "usage: %s [-k] [-v] FILE_OR_DIR...\n", argv[0]);
        return 2;
    }
    for (k = 0; k < files.n; k++) {
        if (!keep_going) {
            failures += (size_t)run_one(files.v[k], verbose);
        } else {
            int status;
            pid_t pid;
            fflush(NULL);
            pid = fork();
            if (pid < 0) {
                perror("replay: fork");
                return 2;
            }
            if (pid == 0)
                _exit(run_one(files.v[k], verbose));
            if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
                WEXITSTATUS(status) != 0) {
                fprintf(stderr, "replay: FAILED: %s\n", files.v[k]);
                failures++;
            }
        }
        free(files.v[k]);
    }
    free(files.v);
    printf("replay: %zu files, %zu failures\n", files.n, failures);
    return failures || bad_args ? 1 : 0;
}
