/*
 * model_config.h - which per-pixel model an acquisition writes: the
 * paper's front/back PTMs (profile 1) or spec 1.1 §15's QUAD9 with an
 * optional horizon and visibility (profile 3), as `ptlf encode` and
 * `ptlf synth` take them (--model, --horizon, --visibility, --vis-dirs).
 */
#ifndef PTLF_MODEL_CONFIG_H
#define PTLF_MODEL_CONFIG_H

#include <stddef.h>
#include <stdint.h>

#include "model_vdir.h"

typedef enum model_kind {
    MODEL_PAPER = 0, /* profile 1 */
    MODEL_QUAD9 = 1  /* profile 3, MODL basis 1 */
} model_kind;

/* The model an acquisition writes unless told (--model). */
#define MODEL_DEFAULT MODEL_QUAD9

typedef struct model_config {
    model_kind kind;
    int horizon;         /* MODL horizon: 0 none, 1 OCT8 */
    int visibility;      /* MODL visibility: 0 none, 1 BITS */
    uint32_t vis_dirs;   /* VDIR directions: 42, 162, 642, 2562 */
    model_below below;   /* bits below the horizon (model_vdir.h) */
} model_config;

/* MODEL_DEFAULT; for QUAD9: OCT8, BITS on 162 directions, below
 * MODEL_BELOW_DEFAULT. */
void model_config_default(model_config *c);

#define MODEL_BELOW_DEFAULT MODEL_BELOW_LIT

/* The option parsers of `--model paper|quad9`, `--horizon none|oct8`,
 * `--visibility none|bits`, `--vis-dirs 42|162|642|2562`: 0, or -1 with
 * "OPT 'VAL': must be ..." in err. */
int model_parse_option(model_config *c, const char *opt, const char *val,
                       char *err, size_t cap);

/* "quad9", "oct8", "bits" / "paper", "none" for ptlf info. */
const char *model_kind_name(model_kind k);

#endif
