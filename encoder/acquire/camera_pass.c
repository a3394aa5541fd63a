/*
 * camera_pass.c - see camera_pass.h.
 */
#include "camera_pass.h"
#include "diag.h"

#include <pthread.h>
#include <string.h>

int cam_pass_check(int threads, int zstd_level, char *err, size_t cap)
{
    if (threads < 1 || threads > CAM_PASS_MAX_THREADS) {
        msg(err, cap, "--threads %d: must be 1 .. %d", threads,
            CAM_PASS_MAX_THREADS);
        return -1;
    }
    if (zstd_level < 0 || zstd_level > 22) {
        msg(err, cap, "--zstd %d: must be 0 (raw) .. 22", zstd_level);
        return -1;
    }
    return 0;
}

uint32_t cam_pass_threads(int threads, uint32_t size)
{
    uint32_t n = (uint32_t)threads;
    return n > size ? size : n;
}

void cam_pass_run(void *job, uint32_t nthreads, void *(*rows)(void *))
{
    cam_pass_worker wk[CAM_PASS_MAX_THREADS];
    pthread_t th[CAM_PASS_MAX_THREADS];
    int started[CAM_PASS_MAX_THREADS] = {0};
    uint32_t t;
    for (t = 0; t < nthreads; t++) {
        wk[t].job = job;
        wk[t].tid = t;
    }
    for (t = 1; t < nthreads; t++)
        started[t] = pthread_create(&th[t], NULL, rows, &wk[t]) == 0;
    rows(&wk[0]);
    for (t = 1; t < nthreads; t++) {
        if (started[t])
            pthread_join(th[t], NULL);
        else
            rows(&wk[t]); /* could not start a thread: do its rows here */
    }
}

uint32_t cam_pass_choose(const quant_range (*range)[12], uint32_t n,
                         ptlf_camera *cam)
{
    uint32_t k, i, clamped = 0;
    for (k = 0; k < 12; k++) {
        quant_range all;
        quant_param q;
        quant_range_init(&all);
        for (i = 0; i < n; i++)
            quant_range_merge(&all, &range[i][k]);
        clamped += (uint32_t)quant_choose(all.lo, all.hi, &q, NULL, NULL);
        cam->scale_q24[k / 6][k % 6] = q.scale_q24;
        cam->bias[k / 6][k % 6] = q.bias;
    }
    return clamped;
}

void cam_pass_params(const ptlf_camera *cam, quant_param qp[12])
{
    int k;
    for (k = 0; k < 12; k++) {
        qp[k].scale_q24 = cam->scale_q24[k / 6][k % 6];
        qp[k].bias = cam->bias[k / 6][k % 6];
    }
}

ptlfw_writer *cam_pass_open(const char *path, const ptlf_camera *cams,
                            uint32_t camera_count, uint16_t tau_q14,
                            const ptlfw_light *lights, uint32_t light_count,
                            const icosphere *cam_sphere, ptlfw_meta *meta,
                            uint32_t meta_count, int zstd_level, char *err,
                            size_t cap)
{
    return cam_pass_open_extra(path, cams, camera_count, tau_q14, lights,
                               light_count, cam_sphere, meta, meta_count,
                               zstd_level, NULL, 0, err, cap);
}

static ptlfw_writer *open_any(const char *path, const ptlf_camera *cams,
                              uint32_t camera_count, uint16_t tau_q14,
                              const ptlfw_light *lights, uint32_t light_count,
                              const icosphere *cam_sphere, ptlfw_meta *meta,
                              uint32_t meta_count, int zstd_level,
                              const ptlfw_extra *extra, uint32_t extra_count,
                              const ptlfw_model *model, char *err, size_t cap);

ptlfw_writer *cam_pass_open_extra(const char *path, const ptlf_camera *cams,
                                  uint32_t camera_count, uint16_t tau_q14,
                                  const ptlfw_light *lights,
                                  uint32_t light_count,
                                  const icosphere *cam_sphere, ptlfw_meta *meta,
                                  uint32_t meta_count, int zstd_level,
                                  const ptlfw_extra *extra,
                                  uint32_t extra_count, char *err, size_t cap)
{
    return open_any(path, cams, camera_count, tau_q14, lights, light_count,
                    cam_sphere, meta, meta_count, zstd_level, extra,
                    extra_count, NULL, err, cap);
}

ptlfw_writer *cam_pass_open_model(const char *path, const ptlf_camera *cams,
                                  uint32_t camera_count,
                                  const ptlfw_light *lights,
                                  uint32_t light_count,
                                  const icosphere *cam_sphere, ptlfw_meta *meta,
                                  uint32_t meta_count, int zstd_level,
                                  const ptlfw_extra *extra,
                                  uint32_t extra_count,
                                  const ptlfw_model *model, char *err,
                                  size_t cap)
{
    return open_any(path, cams, camera_count, 0, lights, light_count,
                    cam_sphere, meta, meta_count, zstd_level, extra,
                    extra_count, model, err, cap);
}

static ptlfw_writer *open_any(const char *path, const ptlf_camera *cams,
                              uint32_t camera_count, uint16_t tau_q14,
                              const ptlfw_light *lights, uint32_t light_count,
                              const icosphere *cam_sphere, ptlfw_meta *meta,
                              uint32_t meta_count, int zstd_level,
                              const ptlfw_extra *extra, uint32_t extra_count,
                              const ptlfw_model *model, char *err, size_t cap)
{
    ptlfw_desc desc;
    ptlfw_options opt;
    uint32_t k;
    for (k = 0; k < meta_count; k++)
        meta[k].value_len = strlen((const char *)meta[k].value);
    memset(&desc, 0, sizeof desc);
    desc.profile = PTLF_PROFILE_LIGHT_FIELD;
    desc.flags = PTLF_FLAG_HAS_BACK | PTLF_FLAG_HAS_DEPTH;
    desc.camera_count = camera_count;
    desc.cameras = cams;
    desc.tau_q14 = tau_q14;
    desc.light_count = light_count;
    desc.lights = lights;
    desc.triangle_count = cam_sphere->triangle_count;
    desc.triangles = (const uint16_t(*)[3])cam_sphere->tri;
    desc.meta_count = meta_count;
    desc.meta = meta;
    desc.extra_count = extra_count;
    desc.extra = extra;
    if (model) {
        desc.profile = PTLF_PROFILE_LIGHT_FIELD_MODEL;
        desc.flags = PTLF_FLAG_HAS_DEPTH;
        desc.model = model;
    }
    memset(&opt, 0, sizeof opt);
    opt.zstd_level = zstd_level;
    opt.filter = PTLFW_FILTER_AUTO;
    return ptlfw_open(path, &desc, &opt, err, cap);
}
