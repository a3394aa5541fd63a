/*
 * mesh_isolated.c - mesh_read_draco: draco in a child process.
 *
 * The fuzz target fuzz/fuzz_mesh.c found out-of-bounds reads and writes
 * inside libdraco 1.5.5's OBJ decoder on malformed files (tests/crashers/
 * mesh/). A library bug must not take the tool down with a segmentation
 * fault, so the child reads the mesh (after mesh_obj_check, which gives
 * the common malformations a clear message) and sends the arrays through
 * a pipe; a child that dies is reported as an unreadable file. With
 * materials (mesh_read_asset) the child sends each material_src after the
 * arrays, its embedded image bytes after it.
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
    uint32_t material_count, has_tri_mat, set_count;
    char units[8], origin[32], asset[256];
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

static int write_images(int fd, const material_src *s)
{
    const material_image *im[3] = {&s->base, &s->normal, &s->mr};
    int k;
    for (k = 0; k < 3; k++)
        if (im[k]->data && write_all(fd, im[k]->data, im[k]->size))
            return -1;
    return 0;
}

static void child(const char *path, int fd, int want_mats)
{
    wire_head h;
    mesh m;
    material_set_src mats;
    uint32_t i;
    int devnull = open("/dev/null", O_WRONLY);
    /* Whatever the library prints when it fails is not for the user. */
    if (devnull >= 0)
        dup2(devnull, 2);
    memset(&h, 0, sizeof h);
    memset(&mats, 0, sizeof mats);
    if (mesh_read_draco_direct(path, &m, want_mats ? &mats : NULL, h.err,
                               sizeof h.err) != 0) {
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
    h.material_count = m.material_count;
    h.has_tri_mat = m.tri_mat != NULL;
    h.set_count = mats.count;
    memcpy(h.units, m.units, sizeof h.units);
    memcpy(h.origin, mats.origin, sizeof h.origin);
    memcpy(h.asset, mats.asset, sizeof h.asset);
    if (write_all(fd, &h, sizeof h) ||
        write_all(fd, m.pos, sizeof *m.pos * m.vertex_count) ||
        write_all(fd, m.tri, sizeof *m.tri * m.triangle_count) ||
        (m.nrm && write_all(fd, m.nrm, sizeof *m.nrm * m.vertex_count)) ||
        (m.uv && write_all(fd, m.uv, sizeof *m.uv * m.vertex_count)) ||
        (m.tri_mat && write_all(fd, m.tri_mat, sizeof *m.tri_mat * m.triangle_count)))
        _exit(2);
    for (i = 0; i < mats.count; i++)
        if (write_all(fd, &mats.items[i], sizeof mats.items[i]) ||
            write_images(fd, &mats.items[i]))
            _exit(2);
    _exit(0);
}

static int read_images(int fd, material_src *s)
{
    material_image *im[3] = {&s->base, &s->normal, &s->mr};
    int k, rc = 0;
    for (k = 0; k < 3; k++) {
        if (!im[k]->data)
            continue;
        im[k]->data = NULL;
        if (rc)
            continue;
        if (im[k]->size > ((size_t)1 << 30) || !(im[k]->data = malloc(im[k]->size ? im[k]->size : 1)) ||
            read_all(fd, im[k]->data, im[k]->size))
            rc = -1;
    }
    s->name[sizeof s->name - 1] = 0;
    return rc;
}

static int read_isolated(const char *path, mesh *m, material_set_src *mats,
                         char *err, size_t cap)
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
        child(path, fds[1], mats != NULL);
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
            memcpy(m->units, h.units, sizeof m->units);
            m->units[sizeof m->units - 1] = 0;
            rc = 0;
            if (h.has_tri_mat) {
                uint32_t f;
                m->material_count = h.material_count;
                if (!(m->tri_mat = malloc(sizeof *m->tri_mat * h.triangle_count)) ||
                    read_all(fds[0], m->tri_mat, sizeof *m->tri_mat * h.triangle_count))
                    rc = -1;
                for (f = 0; rc == 0 && f < h.triangle_count; f++)
                    if (m->tri_mat[f] >= h.material_count)
                        rc = -1;
            }
            if (rc == 0 && mats && h.set_count) {
                uint32_t i;
                if (h.set_count > 65536 ||
                    !(mats->items = calloc(h.set_count, sizeof *mats->items)))
                    rc = -1;
                for (i = 0; rc == 0 && i < h.set_count; i++) {
                    mats->count = i + 1;
                    if (read_all(fds[0], &mats->items[i], sizeof mats->items[i]) ||
                        read_images(fds[0], &mats->items[i]))
                        rc = -1;
                }
                memcpy(mats->origin, h.origin, sizeof mats->origin);
                memcpy(mats->asset, h.asset, sizeof mats->asset);
                mats->origin[sizeof mats->origin - 1] = 0;
                mats->asset[sizeof mats->asset - 1] = 0;
            }
            if (rc != 0) {
                snprintf(err, cap, "%s: the mesh reader stopped early", path);
                mesh_free(m);
                if (mats)
                    material_set_src_free(mats);
            }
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

int mesh_read_draco(const char *path, mesh *m, char *err, size_t cap)
{
    return read_isolated(path, m, NULL, err, cap);
}

int mesh_read_asset(const char *path, mesh *m, material_set_src *mats,
                    char *err, size_t cap)
{
    memset(mats, 0, sizeof *mats);
    return read_isolated(path, m, mats, err, cap);
}
