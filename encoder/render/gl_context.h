/*
 * gl_context.h - a headless OpenGL 4.5 core context on OSMesa (llvmpipe)
 * for the 3D PTM renderer, and shader helpers.
 *
 * Facts this relies on (Mesa 22.3 llvmpipe): OSMesaCreateContextAttribs
 * with the core profile gives GL 4.5; -lOSMesa exports every gl* entry
 * point, so no loader is needed; llvmpipe reads LP_NUM_THREADS once, when
 * the first context of the process is created, and renders the same bytes
 * for the same input and thread count.
 *
 * gl_context_init also sets glibc's heap trim threshold and top pad
 * (mallopt) for the whole process: without it glibc returns and regrows
 * the heap on every draw, which made a 512x512 frame several times slower.
 */
#ifndef PTLF_GL_CONTEXT_H
#define PTLF_GL_CONTEXT_H

#include <stddef.h>
#include <stdint.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

typedef struct gl_context {
    void *osmesa;            /* OSMesaContext */
    uint8_t dummy[4 * 4 * 4]; /* the 4x4 window-system buffer OSMesa wants */
    int threads;             /* LP_NUM_THREADS in effect (0: llvmpipe's default) */
    char renderer[128];
} gl_context;

/* Create and make current. threads > 0 sets LP_NUM_THREADS unless the
 * environment already does (only the first context of a process sees
 * it). Returns 0, or -1 with a message. */
int gl_context_init(gl_context *c, int threads, char *err, size_t cap);
void gl_context_free(gl_context *c);

/* A program from stage sources (NULL entries skipped): vertex, tess
 * control, tess evaluation, geometry, fragment. Each source is prefixed
 * with `header` (the #version line and shared code). Returns the program
 * or 0 with the compiler's log in err. */
GLuint gl_program(const char *header, const char *vs, const char *tcs,
                  const char *tes, const char *gs, const char *fs, char *err,
                  size_t cap);

/* 0 when no GL error is pending, else -1 with a message naming `where`. */
int gl_check(const char *where, char *err, size_t cap);

#endif
