/*
 * law.h - the contact laws of equal spheres (prefix rgl_).
 *
 * A law is its parameters, the impulse it applies and its energy split
 * (rg_collision's dE_n and dE_t). The engine chooses one rg_law per
 * collision and calls its collide function once: the law the parameters
 * ask for, or the TC model's elastic smooth law (rgl_elastic) for a quick
 * repeat collision. The laws are rows of a table (laws.c), each row saying
 * when it applies, checking and defaulting its own parameters and filling
 * an rg_law; the first row that applies is the run's law. A new law is a
 * file with its row and one line in the table.
 *
 * Mixtures keep their own rule (rgc_collide_pair with each pair's
 * rg_contact), since their impulses need the two bodies.
 */
#ifndef RG_LAW_H
#define RG_LAW_H

#include <stddef.h>

#include "collide.h"
#include "simparams.h"
#include "status.h"


typedef struct rg_law rg_law;

/* Apply the law in place to (vi, wi) and (vj, wj), as rgc_collide: n the
 * unit vector from j (its image) to i; out is filled (never NULL). */
typedef void (*rgl_collide_fn)(const rg_law *law, rg_vec3 n, rg_vec3 *vi,
                               rg_vec3 *vj, rg_vec3 *wi, rg_vec3 *wj,
                               rg_collision *out);

struct rg_law {
    rg_material mat;        /* e, beta (beta0 with friction), kappa, d = 1;
                               first, so that a law that only passes it on
                               to a kernel can jump there */
    rgl_collide_fn collide; /* the impulse and the energy split */
    double mu;              /* Walton: Coulomb coefficient (finite) */
    double k[2];            /* the other laws' constants (each law's file
                               says which) */
    const char *name;       /* the row's name, for messages */
};

/* One row of the table. */
typedef struct {
    const char *name;
    /* 1 when p asks for this law (the rows are tried in order) */
    int (*applies)(const struct rg_params *p);
    /* the law's own parameters in range and fit for the rest of p (this
     * row's only, whether it applies or not); 0, or -1 with a message;
     * NULL when rgs_params_check covers them */
    int (*check)(const struct rg_params *p, char *err, size_t errlen);
    /* its parameters' defaults, or NULL when it has none of its own */
    void (*defaults)(struct rg_params *p);
    /* fill law from p (rgl_choose has already set mat and name) */
    void (*setup)(const struct rg_params *p, rg_law *law);
} rgl_type;

/* The rows, last the one that always applies (constant beta). */
extern const rgl_type *const rgl_table[];

/* law = the first row of the table that applies to p (checked). */
void rgl_choose(const struct rg_params *p, rg_law *law);

/* The TC model's law: e = 1, beta = -1 (elastic, spins untouched). */
void rgl_elastic(double kappa, rg_law *law);

/* The viscoelastic restitution e(|gn|) of an impact at normal speed gn
 * for the dissipative constant b (law_visco.c): the series in
 * delta = b |gn|^(1/5), held at delta = 1 beyond. */
double rgl_visco_e(double b, double gn);

/* b of a sphere meeting a flat wall of its own material, from b of two
 * equal spheres: the contact's kappa_B goes as sqrt(R_eff) / m_eff, with
 * R_eff = R and m_eff = m at the wall against R/2 and m/2 between two
 * spheres, so b (as kappa_B^(2/5)) is smaller by 2^(-1/5). */
#define RGL_VISCO_WALL_B(b) ((b) * 0.8705505632961241)

/* Every row's check; RG_ERR_PARAM with the first row's message. */
rg_status rgl_params_check(const struct rg_params *p, char *err,
                           size_t errlen);

/* Every row's defaults. */
void rgl_params_default(struct rg_params *p);

#endif
