/*
 * fuzz_xyz.c - libFuzzer target: extended XYZ configurations through
 * rgx_parse and, when they parse, into a run (rgrun_create_state, which
 * checks the physics) that is advanced a few hundred events.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "run.h"
#include "xyzread.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    rgx_config x;
    if (rgx_parse((const char *)data, size, &x, err, sizeof err) != 0)
        return 0;
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = x.N;
    c.p.phi = x.N * (M_PI / 6.0) / (x.box[0] * x.box[1] * x.box[2]);
    c.p.shear = isnan(x.shear) ? 0.0 : x.shear;
    c.warmup = 0;
    c.collisions = 5;
    if (x.N <= 5000 && rgrun_config_check(&c, err, sizeof err) == RG_OK) {
        double L = rgs_box_side(c.p.N, c.p.phi);
        rgx_fold(&x, (double[3]){L, L, L});
        rg_vec3 *z = calloc((size_t)x.N, sizeof *z);
        rg_run *r = NULL;
        if (z && rgrun_create_state(&c, x.r, x.v ? x.v : z, x.w ? x.w : z, &r,
                                    err, sizeof err) == RG_OK)
            rgrun_advance(r, 300);
        rgrun_destroy(r);
        free(z);
    }
    rgx_free(&x);
    return 0;
}
