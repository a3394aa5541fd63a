/*
 * fuzz_parsers.c - libFuzzer targets for the encoder's parsers of
 * untrusted files: HP .ptm (every format, JPEG planes included, then the
 * conversion to a ptlf camera, the export serialisation and a re-parse of
 * what was exported) and RTIBuilder .lp light files. Built twice, with
 * FUZZ_PARSER_PTM or FUZZ_PARSER_LP defined.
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
#endif
