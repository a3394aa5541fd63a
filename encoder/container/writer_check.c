/*
 * writer_check.c - whether a ptlfw_desc can be written: the rules of the
 * spec that the writer checks before it opens a file (camera records,
 * profile 3's model and QUAN records, profile 4's MODL, QLIN and BTAB), so
 * that a wrong description is refused with a message and nothing on disk.
 */
#include "writer.h"
#include "diag.h"

#include <stdint.h>
#include <string.h>

/* Rule Q1 (spec 1.1 §15.2). */
int ptlfw_quan_ok(const ptlfw_quan *q)
{
    uint64_t b = (uint64_t)(q->bias < 0 ? -(int32_t)q->bias : q->bias);
    return q->scale_q24 >= 1 && (uint64_t)q->scale_q24 * (255 + b) <= (1u << 27);
}

static int check_model(const ptlfw_desc *d, char *err, size_t cap)
{
    const ptlfw_model *m = d->model;
    uint32_t i;
    if (!m || m->basis != 1 || m->coef_count != 9 || m->horizon > 1 ||
        m->visibility > 1) {
        msg(err, cap, "profile 3 needs a model of basis 1 (QUAD9), 9 "
                      "coefficients, horizon and visibility 0 or 1");
        return -1;
    }
    if (d->flags != PTLF_FLAG_HAS_DEPTH || d->tau_q14 != 0) {
        msg(err, cap, "profile 3: flags must be HAS_DEPTH alone and tau 0");
        return -1;
    }
    if (m->visibility &&
        (m->dir_count < 4 || m->dir_count > 2562 || !m->dirs ||
         m->dir_triangle_count < 1 || m->dir_triangle_count > 2 * m->dir_count ||
         !m->dir_triangles)) {
        msg(err, cap, "profile 3: 4..2562 visibility directions and 1..2D "
                      "triangles");
        return -1;
    }
    for (i = 0; d->quan && i < 9 * d->camera_count; i++)
        if (!ptlfw_quan_ok(&d->quan[i])) {
            msg(err, cap, "QUAN record %u: scale %u, bias %d break rule Q1",
                i, d->quan[i].scale_q24, d->quan[i].bias);
            return -1;
        }
    return 0;
}

/* Profile 4's model: R35's P5-P9, R36's Q3, R37's B1, B3, B4 (spec 1.2
 * §16.1-§16.3), so that the writer never writes a file the runtime
 * refuses. */
static int check_image(const ptlfw_desc *d, char *err, size_t cap)
{
    const ptlfw_image *m = d->image;
    uint32_t b, k, P, nq, i;
    int ok;
    if (!m) {
        msg(err, cap, "profile 4 needs an image model");
        return -1;
    }
    b = m->basis;
    k = m->coef_count;
    ok = b == PTLF_BASIS_QUAD9   ? k == 9
         : b == PTLF_BASIS_PTM6  ? k == 6
         : b == PTLF_BASIS_HSH   ? k == 4 || k == 9 || k == 16
         : b == PTLF_BASIS_SH    ? k == 4 || k == 9
         : ptlfw_image_sampled(m)            ? k >= 1 && k <= 48
                                 : 0;
    if (!ok) {
        msg(err, cap, "profile 4: basis %u with %u terms is not in spec "
                      "§16.1", b, k);
        return -1;
    }
    if (ptlfw_image_sampled(m) ? m->layout != PTLF_LAYOUT_MRGB
                   : m->layout > PTLF_LAYOUT_RGB) {
        msg(err, cap, "profile 4: layout %u not allowed for basis %u",
            m->layout, b);
        return -1;
    }
    if (b == PTLF_BASIS_HSH ? m->min_lz_q14 > 16384 : m->min_lz_q14 != 0) {
        msg(err, cap, "profile 4: min_lz_q14 %u (HSH: 0..16384, else 0)",
            m->min_lz_q14);
        return -1;
    }
    P = ptlfw_image_planes(m);
    nq = P + (m->layout == PTLF_LAYOUT_LUM ? 3u : 0u);
    if (!m->qlin) {
        msg(err, cap, "profile 4: QLIN records missing");
        return -1;
    }
    for (i = 0; i < nq; i++)
        if (m->qlin[i][0] > (1 << 27) || m->qlin[i][0] < -(1 << 27) ||
            m->qlin[i][1] > (1 << 28) || m->qlin[i][1] < -(1 << 28)) {
            msg(err, cap, "QLIN record %u: scale %d, offset %d break rule "
                          "Q3", i, m->qlin[i][0], m->qlin[i][1]);
            return -1;
        }
    if (d->camera_count != 1 || d->flags != 0 || d->tau_q14 != 0 ||
        !d->cameras || d->cameras[0].projection != PTLF_PROJ_PLANAR) {
        msg(err, cap, "profile 4: one PLANAR camera, flags 0, tau 0");
        return -1;
    }
    for (i = 0; i < d->light_count; i++)
        if (d->lights[i].use != 1) {
            msg(err, cap, "profile 4: light %u's use must be 1", i);
            return -1;
        }
    if (ptlfw_image_sampled(m)) {
        size_t nv, j;
        if (b == PTLF_BASIS_RBF
                ? m->sample_count < 1 || m->sample_count > 4096 ||
                      m->rbf_k_q16 < 1 || m->rbf_k_q16 > (1u << 26) ||
                      !m->samples
                : m->grid < 2 || m->grid > 64 ||
                      m->sample_count != m->grid * m->grid) {
            msg(err, cap, "profile 4: BTAB breaks rule B1 (N %u, G %u, K %u)",
                m->sample_count, m->grid, m->rbf_k_q16);
            return -1;
        }
        for (i = 0; b == PTLF_BASIS_RBF && i < m->sample_count; i++) {
            int64_t x = m->samples[i][0], y = m->samples[i][1],
                    z = m->samples[i][2], n2 = x * x + y * y + z * z;
            if (n2 - (1 << 28) > (1 << 18) || (1 << 28) - n2 > (1 << 18)) {
                msg(err, cap, "BTAB sample %u is not a unit direction (B3)",
                    i);
                return -1;
            }
        }
        nv = 3 * ((size_t)k + 1) * m->sample_count;
        for (j = 0; m->values && j < nv; j++)
            if (m->values[j] > (1 << 24) || m->values[j] < -(1 << 24)) {
                msg(err, cap, "BTAB value %zu: %d is over 16 (B4)", j,
                    m->values[j]);
                return -1;
            }
        if (!m->values) {
            msg(err, cap, "profile 4: BTAB values missing");
            return -1;
        }
    }
    return 0;
}

int ptlfw_check_desc(const ptlfw_desc *d, char *err, size_t cap)
{
    uint32_t i;
    int lf = d->profile == PTLF_PROFILE_LIGHT_FIELD ||
             d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
    if (d->profile != PTLF_PROFILE_LIGHT_FIELD &&
        d->profile != PTLF_PROFILE_PTM_2D &&
        d->profile != PTLF_PROFILE_LIGHT_FIELD_MODEL &&
        d->profile != PTLF_PROFILE_IMAGE_MODEL) {
        msg(err, cap, "unknown profile %u", d->profile);
        return -1;
    }
    if (d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL &&
        check_model(d, err, cap) != 0)
        return -1;
    if (d->profile == PTLF_PROFILE_IMAGE_MODEL &&
        check_image(d, err, cap) != 0)
        return -1;
    if (d->camera_count < (lf ? 3u : 1u) ||
        d->camera_count > (lf ? PTLF_MAX_CAMERAS : 1u) || !d->cameras) {
        msg(err, cap, "%u cameras: a %s needs %s", d->camera_count,
            lf ? "light field" : "2D PTM", lf ? "3 to 16384" : "exactly 1");
        return -1;
    }
    if ((d->flags & ~3u) || (lf && !(d->flags & PTLF_FLAG_HAS_DEPTH)) ||
        (!lf && d->flags)) {
        msg(err, cap, "flags 0x%x not allowed for this profile", d->flags);
        return -1;
    }
    if (lf && (d->triangle_count < 1 ||
               d->triangle_count > 2u * d->camera_count || !d->triangles)) {
        msg(err, cap, "a light field needs 1 to 2*cameras triangles");
        return -1;
    }
    if (d->light_count > 65536 || (d->light_count && !d->lights)) {
        msg(err, cap, "at most 65536 lights");
        return -1;
    }
    for (i = 0; i < d->extra_count; i++) {
        uint32_t t = d->extra[i].type, first = t & 0xffu;
        if (first < 'a' || first > 'z' || d->extra[i].len < 1 ||
            (i > 0 && t <= d->extra[i - 1].type)) {
            msg(err, cap, "ancillary chunk %u: type 0x%08x is not ancillary, "
                          "empty or out of order", i, t);
            return -1;
        }
    }
    return 0;
}
