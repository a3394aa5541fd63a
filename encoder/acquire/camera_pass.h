/*
 * camera_pass.h - the per-camera fit-and-quantise passes that `ptlf synth`
 * (synth.c) and `ptlf encode` (acquire.c) share: rows of a camera spread
 * over threads, each camera's quantisation parameters from the ranges of
 * its fitted coefficients (spec §6.1), and the light field's writer.
 *
 * Pass 1 fits every pixel and records each of the twelve planes' range
 * (front a0..a5, back a0..a5); cam_pass_choose turns the ranges into the
 * camera record's scales and biases. Pass 2 quantises with them
 * (cam_pass_params, rig_quantise_pixel) and hands the planes to the
 * writer cam_pass_open returned.
 */
#ifndef PTLF_CAMERA_PASS_H
#define PTLF_CAMERA_PASS_H

#include <stddef.h>
#include <stdint.h>

#include "icosphere.h"
#include "quantize.h"
#include "ptlf.h"
#include "writer.h"

#define CAM_PASS_MAX_THREADS 64

/* What each thread's rows function gets: the job and its index. */
typedef struct cam_pass_worker {
    void *job;
    uint32_t tid;
} cam_pass_worker;

/* The settings both acquisitions check first: threads 1 ..
 * CAM_PASS_MAX_THREADS, zstd level 0 .. 22. 0, or -1 with the message. */
int cam_pass_check(int threads, int zstd_level, char *err, size_t cap);

/* Threads a camera of size rows uses: threads, at most one a row. */
uint32_t cam_pass_threads(int threads, uint32_t size);

/* rows(worker) for tid 0 .. nthreads-1 (1 .. CAM_PASS_MAX_THREADS), tid 0
 * on the calling thread; a thread that cannot be started has its rows
 * done on the calling thread. Returns when all are done. */
void cam_pass_run(void *job, uint32_t nthreads, void *(*rows)(void *));

/* Camera record cam's scales and biases for the ranges range[0..n-1]
 * merged per plane; returns how many planes quant_choose clamped. */
uint32_t cam_pass_choose(const quant_range (*range)[12], uint32_t n,
                         ptlf_camera *cam);

/* The twelve planes' quantisation parameters of camera record cam. */
void cam_pass_params(const ptlf_camera *cam, quant_param qp[12]);

/* The light field's writer (PTLF_PROFILE_LIGHT_FIELD, back PTMs and
 * depth, the camera sphere's triangles, automatic filters) with metadata
 * meta[0..meta_count-1], whose value lengths it sets from the strings.
 * NULL with the message in err on failure. */
ptlfw_writer *cam_pass_open(const char *path, const ptlf_camera *cams,
                            uint32_t camera_count, uint16_t tau_q14,
                            const ptlfw_light *lights, uint32_t light_count,
                            const icosphere *cam_sphere, ptlfw_meta *meta,
                            uint32_t meta_count, int zstd_level, char *err,
                            size_t cap);

/* The same with ancillary global chunks extra[0..extra_count-1] (writer.h). */
ptlfw_writer *cam_pass_open_extra(const char *path, const ptlf_camera *cams,
                                  uint32_t camera_count, uint16_t tau_q14,
                                  const ptlfw_light *lights,
                                  uint32_t light_count,
                                  const icosphere *cam_sphere, ptlfw_meta *meta,
                                  uint32_t meta_count, int zstd_level,
                                  const ptlfw_extra *extra,
                                  uint32_t extra_count, char *err, size_t cap);

/* Profile 3 (spec 1.1 §15): the same with the model (writer.h); HAS_DEPTH
 * alone, tau 0, the lights as given (their use 1). */
ptlfw_writer *cam_pass_open_model(const char *path, const ptlf_camera *cams,
                                  uint32_t camera_count,
                                  const ptlfw_light *lights,
                                  uint32_t light_count,
                                  const icosphere *cam_sphere, ptlfw_meta *meta,
                                  uint32_t meta_count, int zstd_level,
                                  const ptlfw_extra *extra,
                                  uint32_t extra_count,
                                  const ptlfw_model *model, char *err,
                                  size_t cap);

#endif
