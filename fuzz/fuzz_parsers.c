/*
 * fuzz_parsers.c - libFuzzer targets for the encoder's parsers of
 * untrusted files: HP .ptm (every format, JPEG planes included, then the
 * conversion to a ptlf camera, the export serialisation and a re-parse of
 * what was exported), RTIBuilder .lp light files, CHI .rti (HSH) files
 * (what parses serialises back to the same bytes) and relight info.json
 * (what parses prints and re-parses to the same header). Built once per
 * target, with FUZZ_PARSER_PTM, _LP, _RTI or _RELIGHT defined.
 */
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#if defined(FUZZ_PARSER_PTM)
#include "hp_ptm.h"
#include "ptm_convert.h"
#include "quantize.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t *copy = fz_dup(data, size);
    hp_ptm p;
    char err[512];
    if (size > (1u << 20)) /* keep executions fast */
        size = 1u << 20;
    if (hp_ptm_parse(copy, size, &p, err, sizeof err) == 0) {
        ptm2d q;
        char note[256];
        FZ_ASSERT(p.width >= 1 && p.height >= 1 &&
                      p.width <= HP_PTM_MAX_DIMENSION &&
                      p.height <= HP_PTM_MAX_DIMENSION,
                  "parsed dimensions %ux%u", p.width, p.height);
        if ((uint64_t)p.width * p.height <= 65536 &&
            ptm2d_from_hp(&p, &q, note, sizeof note, err, sizeof err) == 0) {
            hp_ptm back, again;
            uint8_t *ser;
            size_t n;
            int k;
            for (k = 0; k < 6; k++) {
                quant_param qp = {q.cam.scale_q24[0][k], q.cam.bias[0][k]};
                FZ_ASSERT(quant_c5_ok(qp), "conversion broke rule C5");
            }
            if (ptm2d_to_hp(&q, &back, err, sizeof err) == 0 &&
                hp_ptm_serialise_lrgb(&back, &ser, &n, err, sizeof err) == 0) {
                /* What we export, we read back to the same planes. */
                FZ_ASSERT(hp_ptm_parse(ser, n, &again, err, sizeof err) == 0,
                          "exported PTM does not parse: %s", err);
                FZ_ASSERT(!memcmp(again.planes, back.planes,
                                  9 * (size_t)back.width * back.height),
                          "export/import changed the planes");
                hp_ptm_free(&again);
                free(ser);
            }
            hp_ptm_free(&back);
            ptm2d_free(&q);
        }
        hp_ptm_free(&p);
    } else {
        FZ_ASSERT(err[0] != 0, "refused without a message");
    }
    free(copy);
    return 0;
}

#elif defined(FUZZ_PARSER_LP)
#include "lp_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = (char *)fz_dup(data, size);
    lp_file lp;
    char err[512];
    if (lp_parse(text ? text : "", size, "dir", &lp, err, sizeof err) == 0) {
        uint32_t i;
        FZ_ASSERT(lp.count >= 1 && lp.count <= LP_MAX_LIGHTS, "count %u",
                  lp.count);
        for (i = 0; i < lp.count; i++) {
            double n = lp.dir[i][0] * lp.dir[i][0] +
                       lp.dir[i][1] * lp.dir[i][1] + lp.dir[i][2] * lp.dir[i][2];
            FZ_ASSERT(n > 0.999999 && n < 1.000001, "light %u not unit", i);
            FZ_ASSERT(lp.paths[i] && lp.paths[i][0], "light %u: no path", i);
        }
        lp_free(&lp);
    } else {
        FZ_ASSERT(err[0] != 0, "refused without a message");
    }
    free(text);
    return 0;
}

#elif defined(FUZZ_PARSER_RTI)
#include "rti_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t *copy = fz_dup(data, size);
    rti_image im;
    char err[512] = "";
    if (rti_file_parse(copy, size, &im, err, sizeof err) == 0) {
        uint8_t *ser;
        size_t n;
        FZ_ASSERT(im.width >= 1 && im.height >= 1 &&
                      im.width <= RTI_MAX_DIMENSION &&
                      im.height <= RTI_MAX_DIMENSION,
                  "parsed dimensions %ux%u", im.width, im.height);
        FZ_ASSERT(im.nplanes == 3 * im.nterms &&
                      (im.nterms == 4 || im.nterms == 9 || im.nterms == 16),
                  "%u planes, %u terms", im.nplanes, im.nterms);
        FZ_ASSERT(rti_image_check(&im, err, sizeof err) == 0,
                  "parsed image fails its check: %s", err);
        /* what parses, serialises back to the same bytes */
        FZ_ASSERT(rti_file_serialise(&im, &ser, &n, err, sizeof err) == 0,
                  "parsed .rti does not serialise: %s", err);
        FZ_ASSERT(n == size && !memcmp(ser, copy, n),
                  "round trip changed the bytes (%zu -> %zu)", size, n);
        free(ser);
        rti_image_free(&im);
    } else {
        FZ_ASSERT(err[0] != 0, "refused without a message");
        FZ_ASSERT(im.planes == NULL && im.scale == NULL,
                  "refused but left allocations");
    }
    free(copy);
    return 0;
}

#elif defined(FUZZ_PARSER_RELIGHT)
#include "relight_dir.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = (char *)fz_dup(data, size);
    rti_image im, again;
    char err[512] = "";
    if (relight_info_parse(text ? text : "", size, &im, err, sizeof err) == 0) {
        char *json;
        uint32_t p;
        FZ_ASSERT(rti_image_check_header(&im, err, sizeof err) == 0,
                  "parsed header fails its check: %s", err);
        FZ_ASSERT(im.quant == RTI_QUANT_RELIGHT, "convention");
        FZ_ASSERT(!im.basis_u8 || im.basis_f, "basis not decoded");
        /* what parses prints and re-parses to the same header */
        json = relight_info_serialise(&im, im.relight.quality, err, sizeof err);
        FZ_ASSERT(json != NULL, "parsed info.json does not print: %s", err);
        FZ_ASSERT(relight_info_parse(json, strlen(json), &again, err,
                                     sizeof err) == 0,
                  "printed info.json does not parse: %s", err);
        FZ_ASSERT(again.width == im.width && again.height == im.height &&
                      again.basis == im.basis && again.colour == im.colour &&
                      again.nplanes == im.nplanes &&
                      again.nlights == im.nlights && again.ndim == im.ndim,
                  "header changed through print/parse");
        for (p = 0; p < im.nplanes; p++)
            FZ_ASSERT(again.scale[p] == im.scale[p] &&
                          again.bias[p] == im.bias[p],
                      "plane %u scale/bias changed", p);
        for (p = 0; p < 3 * im.nlights; p++)
            FZ_ASSERT(again.lights[p] == im.lights[p], "light changed");
        rti_image_free(&again);
        free(json);
        rti_image_free(&im);
    } else {
        FZ_ASSERT(err[0] != 0, "refused without a message");
        FZ_ASSERT(im.scale == NULL && im.lights == NULL,
                  "refused but left allocations");
    }
    free(text);
    return 0;
}
#endif
