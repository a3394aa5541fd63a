/*
 * mesh_isolated.c - mesh_read_draco: draco in a child process.
 *
 * The fuzz target fuzz/fuzz_mesh.c found out-of-bounds reads and writes
 * inside libdraco 1.5.5's OBJ decoder on malformed files (tests/crashers/
 * mesh/). A library bug must not take the tool down with a segmentation
 * fault, so the child reads the mesh (after mesh_obj_check, which gives
 * the common malformations a clear message) and sends the arrays through
 * a pipe; a child that dies is reported as an unreadable file.
 */
#define _POSIX_C_SOURCE 200809L
#include "mesh.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mesh_obj_check.h"

typedef struct wire_head {
    uint32_t vertex_count, triangle_count;
    int32_t has_nrm, has_uv, normals_from_file, uv_from_file;
    char uv_mode[16];
    char err[512]; /* the child's message when it failed */
    int32_t ok;
} wire_head;

static int write_all(int fd, const void *p, size_t n)
{
    const char *c = p;
    while (n > 0) {
        ssize_t w = write(fd, c, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        c += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *p, size_t n)
{
    char *c = p;
    while (n > 0) {
        ssize_t r = read(fd, c, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        c += r;
        n -= (size_t)r;
    }
    return 0;
}

static void child(const char *path, int fd)
{
    wire_head h;
    mesh m;
    int devnull = open("/dev/null", O_WRONLY);
    /* Whatever the library prints when it fails is not for the user. */
    if (devnull >= 0)
        dup2(devnull, 2);
    memset(&h, 0, sizeof h);
    if (mesh_read_draco_direct(path, &m, h.err, sizeof h.err) != 0) {
        write_all(fd, &h, sizeof h);
        _exit(1);
    }
    h.ok = 1;
    h.vertex_count = m.vertex_count;
    h.triangle_count = m.triangle_count;
    h.has_nrm = m.nrm != NULL;
    h.has_uv = m.uv != NULL;
    h.normals_from_file = m.normals_from_file;
    h.uv_from_file = m.uv_from_file;
    memcpy(h.uv_mode, m.uv_mode, sizeof h.uv_mode);
    if (write_all(fd, &h, sizeof h) ||
        write_all(fd, m.pos, sizeof *m.pos * m.vertex_count) ||
        write_all(fd, m.tri, sizeof *m.tri * m.triangle_count) ||
        (m.nrm && write_all(fd, m.nrm, sizeof *m.nrm * m.vertex_count)) ||
        (m.uv && write_all(fd, m.uv, sizeof *m.uv * m.vertex_count)))
        _exit(2);
    _exit(0);
}

int mesh_read_draco(const char *path, mesh *m, char *err, size_t cap)
{
    int fds[2], status = 0, rc = -1;
    pid_t pid;
    wire_head h;
    char why[256];
    memset(m, 0, sizeof *m);
    if (access(path, R_OK) != 0) {
        snprintf(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (mesh_obj_check(path, why, sizeof why) != 0) {
        snprintf(err, cap, "%s: not a valid OBJ mesh: %s", path, why);
        return -1;
    }
    if (pipe(fds) != 0) {
        snprintf(err, cap, "cannot start the mesh reader: %s", strerror(errno));
        return -1;
    }
    fflush(NULL);
    pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        snprintf(err, cap, "cannot start the mesh reader: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        close(fds[0]);
        child(path, fds[1]);
    }
    close(fds[1]);
    memset(&h, 0, sizeof h);
    if (read_all(fds[0], &h, sizeof h) == 0 && h.ok) {
        if (h.vertex_count == 0 || h.triangle_count == 0 ||
            mesh_alloc(m, h.vertex_count, h.triangle_count, h.has_nrm,
                       h.has_uv) != 0) {
            snprintf(err, cap, "%s: out of memory for the mesh", path);
        } else if (read_all(fds[0], m->pos, sizeof *m->pos * h.vertex_count) ||
                   read_all(fds[0], m->tri, sizeof *m->tri * h.triangle_count) ||
                   (h.has_nrm &&
                    read_all(fds[0], m->nrm, sizeof *m->nrm * h.vertex_count)) ||
                   (h.has_uv &&
                    read_all(fds[0], m->uv, sizeof *m->uv * h.vertex_count))) {
            snprintf(err, cap, "%s: the mesh reader stopped early", path);
            mesh_free(m);
        } else {
            m->normals_from_file = h.normals_from_file;
            m->uv_from_file = h.uv_from_file;
            memcpy(m->uv_mode, h.uv_mode, sizeof m->uv_mode);
            m->uv_mode[sizeof m->uv_mode - 1] = 0;
            rc = 0;
        }
    } else if (h.err[0]) {
        h.err[sizeof h.err - 1] = 0;
        snprintf(err, cap, "%s", h.err);
    }
    close(fds[0]);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (rc != 0 && !h.err[0]) {
        if (WIFSIGNALED(status))
            snprintf(err, cap, "%s: not a readable mesh (the draco reader "
                               "crashed on it: signal %d)",
                     path, WTERMSIG(status));
        else if (!err[0])
            snprintf(err, cap, "%s: not a readable mesh", path);
    }
    return rc;
}
