/*
 * laws.c - the table of contact laws (law.h) and its two basic rows.
 *
 * Constant beta (Walton / Lun, rgc_collide) applies always and is the last
 * row; Walton's Coulomb friction (rgc_collide_walton) applies at a finite
 * mu. Each law's collide function only passes its parameters on to the
 * kernel in collide.c, so that a run gives the bits of calling the kernel
 * directly.
 */
#include "law.h"

#include <math.h>

#include "simparams.h"

/* ------------------------------------------------------------------ */
/* constant beta                                                       */

static void const_collide(const rg_law *law, rg_vec3 n, rg_vec3 *vi,
                          rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                          rg_collision *out)
{
    rgc_collide(&law->mat, n, vi, vj, wi, wj, out);
}

static int const_applies(const rg_params *p)
{
    (void)p;
    return 1;
}

static void const_setup(const rg_params *p, rg_law *law)
{
    (void)p;
    law->collide = const_collide;
}

/* e, beta and kappa are checked by rgs_params_check */
static const rgl_type rgl_const = {"constant beta", const_applies, NULL, NULL,
                                   const_setup};

/* ------------------------------------------------------------------ */
/* Walton's friction (mu, beta0)                                       */

static void walton_collide(const rg_law *law, rg_vec3 n, rg_vec3 *vi,
                           rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                           rg_collision *out)
{
    rgc_collide_walton(&law->mat, law->mu, n, vi, vj, wi, wj, out);
}

static int walton_applies(const rg_params *p) { return p->mu < HUGE_VAL; }

static void walton_setup(const rg_params *p, rg_law *law)
{
    law->collide = walton_collide;
    law->mu = p->mu;
}

/* mu >= 0 is checked by rgs_params_check, its default set by
 * rgs_params_default */
static const rgl_type rgl_walton = {"Walton friction", walton_applies, NULL,
                                    NULL, walton_setup};

/* ------------------------------------------------------------------ */
/* the table                                                           */

/* the rows in files of their own */
extern const rgl_type rgl_visco; /* law_visco.c */

const rgl_type *const rgl_table[] = {&rgl_visco, &rgl_walton, &rgl_const,
                                     NULL};

void rgl_choose(const rg_params *p, rg_law *law)
{
    const rgl_type *const *row = rgl_table;
    while (row[1] && !(*row)->applies(p)) row++;
    *law = (rg_law){{p->e, p->beta, p->kappa, 1.0}, NULL, HUGE_VAL,
                    {0.0, 0.0}, (*row)->name};
    (*row)->setup(p, law);
}

void rgl_elastic(double kappa, rg_law *law)
{
    *law = (rg_law){{1.0, -1.0, kappa, 1.0}, const_collide, HUGE_VAL,
                    {0.0, 0.0}, "elastic smooth (TC model)"};
}

rg_status rgl_params_check(const rg_params *p, char *err, size_t errlen)
{
    for (const rgl_type *const *row = rgl_table; *row; row++)
        if ((*row)->check && (*row)->check(p, err, errlen) != 0)
            return RG_ERR_PARAM;
    return RG_OK;
}

void rgl_params_default(rg_params *p)
{
    for (const rgl_type *const *row = rgl_table; *row; row++)
        if ((*row)->defaults) (*row)->defaults(p);
}
