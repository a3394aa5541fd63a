/*
 * render_depth.c - the novel-view renderer's depth search (render.c,
 * steps 2-3): whether a point of the view ray is in free space, and the
 * refinement towards the surface, on what the cameras see there
 * (render_probe.h).
 */
#include "render_probe.h"

#if !PTLF_RENDER_FAST
/* The probe out of line: builds for size call this one (render_probe.h);
 * fast builds inline it everywhere. */
int ptlf_probe_at(const rcam *c, const ptlf_planes *p, const int32_t dc[3],
                  int64_t t, probe *pr)
{
    return probe_at_inl(c, p, dc, t, pr);
}
#endif

/* Is the ray point at t in free space? The main camera decides where it
 * sees the point in front of its surface (or past its silhouette, or not
 * at all); where it sees the point behind its surface, the point may be
 * hidden from it by a nearer part of the object, and then the other
 * cameras seeing it clearly in front of their surfaces make it free.
 * *pm: the main camera's probe, *pm_ok whether it saw the point. */
int ptlf_ray_is_free(const pix *P, int64_t t, probe *pm, int *pm_ok)
{
    int m = P->main_cam, o;
    *pm_ok = PROBE_AT(P->c[m], &P->sl[m]->planes, P->dc[m], t, pm);
    if (!*pm_ok || pm->f == NO_SURFACE || pm->f < 0)
        return 1;
    for (o = 0; o < 3; o++) {
        probe po;
        /* past another camera's silhouette is free space too, when that
         * camera counts (its weight is not negligible) */
        if (o != m && PROBE_AT(P->c[o], &P->sl[o]->planes, P->dc[o], t, &po) &&
            (po.f == NO_SURFACE ? P->w[o] >= 256 : po.f < -P->tol))
            return 1;
    }
    return 0;
}

/* Iterative refinement with the main camera from ray parameter t0: project
 * the ray point into the camera, read its depth, take the surface point on
 * the camera ray and put it back onto the view ray (t -> g(t)), with
 * secant steps on g(t) - t once two points are known (plain steps
 * converge slowly where the view and camera rays meet at a wide angle).
 * Returns 1 with *t = g(t) and *pm the main camera's probe when
 * |g(t) - t| is below 1/8 of the camera's pixel inside [lo, hi]; 0 when the camera sees no
 * surface there or the iteration leaves the interval or does not
 * converge. */
int ptlf_refine_hit(const pix *P, int64_t t0, int64_t lo, int64_t hi,
                    int64_t *t, probe *pm)
{
    const rcam *c = P->c[P->main_cam];
    const int32_t *dc = P->dc[P->main_cam];
    int64_t tt = t0, tp = 0, hp = 0;
    int it, k;
    for (it = 0; it < REFINE_STEPS; it++) {
        int64_t ratio, nt = 0, h, next;
        if (!PROBE_AT(c, &P->sl[P->main_cam]->planes, dc, tt, pm) ||
            pm->f == NO_SURFACE)
            return 0;
        /* (S - E) . dir in the camera's frame, S = C + (X - C) depth /
         * dist: one division per step */
        ratio = ptlf_sdiv64((pm->dist - pm->f) * ((int64_t)1 << 30), pm->dist);
        for (k = 0; k < 3; k++)
            nt += ptlf_asr64(
                dc[k] * (ptlf_asr64(pm->vc[k] * ratio, 30) - c->eye_c[k]), 30);
        h = nt - tt;
        if (nt < lo || nt > hi)
            return 0;
        if (h > -c->conv && h < c->conv) {
            *t = nt;
            return 1;
        }
        next = nt;
        if (it > 0 && h != hp) {
            /* the zero of the line through (tp, hp) and (tt, h) */
            int64_t sc = tt - ptlf_sdiv64(h * (tt - tp), h - hp);
            if (sc > lo && sc < hi)
                next = sc;
        }
        tp = tt;
        hp = h;
        tt = next;
    }
    return 0;
}
