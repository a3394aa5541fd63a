/*
 * open_container.c - see open_container.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "open_container.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

const char *chunk_label(ptlf_decoder *d, uint32_t index, char *buf, size_t cap)
{
    ptlf_chunk c;
    char t[5];
    int i;
    if (index == PTLF_GLOBAL || ptlf_get_chunk(d, index, &c) != PTLF_OK) {
        snprintf(buf, cap, "header");
        return buf;
    }
    for (i = 0; i < 4; i++) {
        unsigned char ch = (unsigned char)(c.type >> (8 * i));
        t[i] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
    }
    t[4] = 0;
    if (c.camera == PTLF_GLOBAL)
        snprintf(buf, cap, "chunk %u %s", index, t);
    else
        snprintf(buf, cap, "chunk %u %s of camera %u", index, t, c.camera);
    return buf;
}

void report_status(container *c, const char *what, ptlf_status s)
{
    char where[64];
    uint32_t chunk = ptlf_error_chunk(&c->dec);
    if (chunk == PTLF_GLOBAL)
        snprintf(where, sizeof where, "header or index");
    else {
        /* The failed decoder refuses queries; read the entry directly. */
        ptlf_decoder copy = c->dec;
        copy.sticky = PTLF_OK;
        chunk_label(&copy, chunk, where, sizeof where);
    }
    fprintf(stderr, "ptlf: %s: %s: %s (%s, in %s)\n", c->path, what,
            ptlf_status_message(s), ptlf_status_name(s), where);
}

int container_open(container *c, const char *path)
{
    struct stat st;
    ptlf_limits lim;
    size_t ws_size;
    int fd;
    ptlf_status s;
    memset(c, 0, sizeof *c);
    c->path = path;
    fd = open(path, O_RDONLY);
    if (fd < 0 || fstat(fd, &st) != 0) {
        fprintf(stderr, "ptlf: %s: cannot open: %s\n", path, strerror(errno));
        if (fd >= 0)
            close(fd);
        return PTLF_E_IO;
    }
    if (!S_ISREG(st.st_mode)) {
        fprintf(stderr, "ptlf: %s: not a regular file\n", path);
        close(fd);
        return PTLF_E_IO;
    }
    c->size = (size_t)st.st_size;
    if (c->size > 0) {
        void *m = mmap(NULL, c->size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (m == MAP_FAILED) {
            fprintf(stderr, "ptlf: %s: cannot map: %s\n", path,
                    strerror(errno));
            close(fd);
            return PTLF_E_IO;
        }
        c->data = m;
    }
    close(fd);
    ptlf_limits_default(&lim);
    ws_size = ptlf_workspace_size(&lim);
    c->ws = aligned_alloc(64, (ws_size + 63) & ~(size_t)63);
    if (!c->ws) {
        fprintf(stderr, "ptlf: out of memory\n");
        container_close(c);
        return PTLF_E_WORKSPACE;
    }
    s = ptlf_open_memory(&c->dec, c->data, c->size, &lim, c->ws, ws_size);
    if (s != PTLF_OK) {
        report_status(c, "invalid", s);
        return (int)s;
    }
    return 0;
}

void container_close(container *c)
{
    if (c->data)
        munmap((void *)c->data, c->size);
    free(c->ws);
    c->data = NULL;
    c->ws = NULL;
}
