/*
 * model_basis.c - see model_basis.h.
 */
#include "model_basis.h"

#include <math.h>

void model_quad9(const double l[3], double b[MODEL_K])
{
    double x = l[0], y = l[1], z = l[2];
    b[0] = 1;
    b[1] = x;
    b[2] = y;
    b[3] = z;
    b[4] = x * y;
    b[5] = y * z;
    b[6] = z * x;
    b[7] = x * x - y * y;
    b[8] = (3 * z * z - 1) / 2;
}

static double sgn(double x) { return x >= 0 ? 1 : -1; }

/* floor((255 p + 255) / 2 + 1/2) clamped to 0..255: halves round up. */
static uint8_t oct_code(double p)
{
    double c = floor((255 * p + 255) / 2 + 0.5);
    return (uint8_t)(c < 0 ? 0 : (c > 255 ? 255 : c));
}

void model_oct_encode(const double n[3], uint8_t uv[2])
{
    double s = fabs(n[0]) + fabs(n[1]) + fabs(n[2]), px, py;
    if (!(s > 0)) { /* no normal: the camera-facing one (spec §15.4) */
        uv[0] = uv[1] = 128;
        return;
    }
    px = n[0] / s;
    py = n[1] / s;
    if (n[2] < 0) {
        double qx = (1 - fabs(py)) * sgn(px), qy = (1 - fabs(px)) * sgn(py);
        px = qx;
        py = qy;
    }
    uv[0] = oct_code(px);
    uv[1] = oct_code(py);
}
