/*
 * model_config.c - see model_config.h.
 */
#include "model_config.h"
#include "diag.h"

#include <stdlib.h>
#include <string.h>

void model_config_default(model_config *c)
{
    memset(c, 0, sizeof *c);
    c->kind = MODEL_DEFAULT;
    c->horizon = 1;
    c->visibility = 1;
    c->vis_dirs = 162;
    c->below = MODEL_BELOW_DEFAULT;
}

const char *model_kind_name(model_kind k)
{
    return k == MODEL_QUAD9 ? "quad9" : "paper";
}

int model_parse_option(model_config *c, const char *opt, const char *val,
                       char *err, size_t cap)
{
    if (!strcmp(opt, "--model")) {
        if (!strcmp(val, "paper"))
            c->kind = MODEL_PAPER;
        else if (!strcmp(val, "quad9"))
            c->kind = MODEL_QUAD9;
        else
            goto bad;
    } else if (!strcmp(opt, "--horizon")) {
        if (!strcmp(val, "none"))
            c->horizon = 0;
        else if (!strcmp(val, "oct8"))
            c->horizon = 1;
        else
            goto bad;
    } else if (!strcmp(opt, "--visibility")) {
        if (!strcmp(val, "none"))
            c->visibility = 0;
        else if (!strcmp(val, "bits"))
            c->visibility = 1;
        else
            goto bad;
    } else if (!strcmp(opt, "--vis-dirs")) {
        if (!strcmp(val, "42"))
            c->vis_dirs = 42;
        else if (!strcmp(val, "162"))
            c->vis_dirs = 162;
        else if (!strcmp(val, "642"))
            c->vis_dirs = 642;
        else if (!strcmp(val, "2562"))
            c->vis_dirs = 2562;
        else
            goto bad;
    } else if (!strcmp(opt, "--vis-below")) {
        if (!strcmp(val, "lit"))
            c->below = MODEL_BELOW_LIT;
        else if (!strcmp(val, "shadow"))
            c->below = MODEL_BELOW_SHADOW;
        else if (!strcmp(val, "test"))
            c->below = MODEL_BELOW_TEST;

        else
            goto bad;
    } else {
        msg(err, cap, "internal: %s is not a model option", opt);
        return -1;
    }
    return 0;
bad:
    msg(err, cap, "%s '%s': must be %s", opt, val,
        !strcmp(opt, "--model")        ? "paper or quad9"
        : !strcmp(opt, "--horizon")    ? "none or oct8"
        : !strcmp(opt, "--visibility") ? "none or bits"
        : !strcmp(opt, "--vis-dirs")   ? "42, 162, 642 or 2562"
                                       : "lit, shadow or test");
    return -1;
}
