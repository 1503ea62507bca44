/*
 * boundary.c - the cold half of the boundaries (see boundary.h): the wrap
 * tables, the rows' frames and flows, the Lees-Edwards image offset.
 */
#include "boundary.h"

#include <math.h>

void rgb_wrap_tables(int nc, int *idx, signed char *img)
{
    for (int cu = -nc - 2; cu < 2 * nc + 2; cu++) {
        int k = 0, c = cu;
        while (c < 0) c += nc, k--;
        while (c >= nc) c -= nc, k++;
        idx[cu + nc + 2] = c;
        img[cu + nc + 2] = (signed char)k;
    }
}

double rgb_row_offset(int cy, int nc, double S, double L)
{
    double o = fmod((cy - 0.5 * (nc - 1)) * S, L);
    return o < 0.0 ? o + L : o;
}

double rgb_row_flow(double shear, int cy, double w, double L)
{
    return rgb_flow(shear, (cy + 0.5) * w - 0.5 * L);
}

double rgb_to_row_frame(double x, double off, double L)
{
    double xf = x - off;
    if (xf < 0.0) xf += L;
    if (xf >= L) xf -= L;
    return xf < L ? xf : 0.0;
}

double rgb_from_row_frame(double x, double off, double L)
{
    x += off;
    if (x >= L) x -= L;
    if (x < 0.0) x += L;
    if (x >= L) x = 0.0;
    return x;
}

double rgb_shear_offset(int nc, double S, double L)
{
    double d = fmod(nc * S, L);
    if (d < 0.0) d += L;
    return d >= L ? 0.0 : d;
}

double rgb_offset_after(double delta, double shear, double L, double dt)
{
    /* the image moves with shear L */
    double d = fmod(delta + rgb_flow(shear, L) * dt, L);
    return d < 0.0 ? d + L : d;
}
