/*
 * gl_context.c - see gl_context.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "gl_context.h"
#include "diag.h"

#include <GL/osmesa.h>
#include <malloc.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int gl_context_init(gl_context *c, int threads, char *err, size_t cap)
{
    static const int attr[] = {OSMESA_FORMAT, OSMESA_RGBA,
                               OSMESA_DEPTH_BITS, 0,
                               OSMESA_STENCIL_BITS, 0,
                               OSMESA_ACCUM_BITS, 0,
                               OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 4,
                               OSMESA_CONTEXT_MINOR_VERSION, 5,
                               0};
    const char *lp = getenv("LP_NUM_THREADS");
    memset(c, 0, sizeof *c);
    if (threads > 0 && !lp) {
        char v[16];
        snprintf(v, sizeof v, "%d", threads);
        setenv("LP_NUM_THREADS", v, 1);
        lp = getenv("LP_NUM_THREADS");
    }
    c->threads = lp ? atoi(lp) : 0;
    /* Keep glibc from trimming and regrowing the heap on every draw. */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
    c->osmesa = OSMesaCreateContextAttribs(attr, NULL);
    if (!c->osmesa) {
        msg(err, cap, "cannot create an OpenGL 4.5 core context with OSMesa "
                      "(is libosmesa6 with llvmpipe installed?)");
        return -1;
    }
    if (!OSMesaMakeCurrent((OSMesaContext)c->osmesa, c->dummy,
                           GL_UNSIGNED_BYTE, 4, 4)) {
        OSMesaDestroyContext((OSMesaContext)c->osmesa);
        c->osmesa = NULL;
        msg(err, cap, "OSMesaMakeCurrent failed");
        return -1;
    }
    snprintf(c->renderer, sizeof c->renderer, "%s, %s",
             (const char *)glGetString(GL_RENDERER),
             (const char *)glGetString(GL_VERSION));
    return 0;
}

void gl_context_free(gl_context *c)
{
    if (c && c->osmesa) {
        OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
        OSMesaDestroyContext((OSMesaContext)c->osmesa);
        c->osmesa = NULL;
    }
}

int gl_check(const char *where, char *err, size_t cap)
{
    GLenum e = glGetError(), first = e;
    if (e == GL_NO_ERROR)
        return 0;
    while (e != GL_NO_ERROR)
        e = glGetError();
    msg(err, cap, "OpenGL error 0x%x in %s", first, where);
    return -1;
}

static GLuint stage(GLenum type, const char *header, const char *src,
                    char *err, size_t cap)
{
    static const char *names[] = {"vertex", "tess control", "tess eval",
                                  "geometry", "fragment"};
    const char *parts[2] = {header ? header : "", src};
    GLuint s = glCreateShader(type);
    GLint ok = 0;
    glShaderSource(s, 2, parts, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        int i = type == GL_VERTEX_SHADER            ? 0
                : type == GL_TESS_CONTROL_SHADER    ? 1
                : type == GL_TESS_EVALUATION_SHADER ? 2
                : type == GL_GEOMETRY_SHADER        ? 3
                                                    : 4;
        log[0] = 0;
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        msg(err, cap, "%s shader: %s", names[i], log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

GLuint gl_program(const char *header, const char *vs, const char *tcs,
                  const char *tes, const char *gs, const char *fs, char *err,
                  size_t cap)
{
    const char *src[5] = {vs, tcs, tes, gs, fs};
    static const GLenum types[5] = {GL_VERTEX_SHADER, GL_TESS_CONTROL_SHADER,
                                    GL_TESS_EVALUATION_SHADER,
                                    GL_GEOMETRY_SHADER, GL_FRAGMENT_SHADER};
    GLuint sh[5] = {0}, p;
    GLint ok = 0;
    int i;
    p = glCreateProgram();
    for (i = 0; i < 5; i++) {
        if (!src[i])
            continue;
        sh[i] = stage(types[i], header, src[i], err, cap);
        if (!sh[i])
            goto fail;
        glAttachShader(p, sh[i]);
    }
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048];
        log[0] = 0;
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        msg(err, cap, "shader link: %s", log);
        goto fail;
    }
    for (i = 0; i < 5; i++)
        if (sh[i])
            glDeleteShader(sh[i]);
    return p;
fail:
    for (i = 0; i < 5; i++)
        if (sh[i])
            glDeleteShader(sh[i]);
    glDeleteProgram(p);
    return 0;
}
