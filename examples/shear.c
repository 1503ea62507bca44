/*
 * shear.c - a sheared steady state through libroughgas: configure a run,
 * advance it to its end, print theta/T and Lambda with their errors.
 *
 *   cc shear.c $(pkg-config --cflags --libs roughgas) -o shear && ./shear
 *
 * It also compiles as C++ (the headers are extern "C").
 */
#include <stdio.h>
#include <roughgas.h>

int main(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 500;         /* spheres */
    c.p.phi = 0.05;      /* volume fraction */
    c.p.e = 0.7;         /* normal restitution */
    c.p.beta = 0.5;      /* tangential restitution */
    c.p.shear = 1.0;     /* Lees-Edwards shear rate */
    c.p.seed = 11;
    c.warmup = 50;       /* collisions per particle discarded */
    c.collisions = 100;  /* collisions per particle measured */
    char err[256];
    if (rgrun_config_check(&c, err, sizeof err) != RG_OK) {
        fprintf(stderr, "shear: %s\n", err);
        return 1;
    }
    rg_run *r = NULL;
    if (rgrun_create(&c, &r, err, sizeof err) != RG_OK) {
        fprintf(stderr, "shear: %s\n", err);
        return 1;
    }
    rg_status st;
    while ((st = rgrun_advance(r, 100000)) == RG_OK)
        ;
    if (st != RG_END) {
        fprintf(stderr, "shear: %s\n", rgrun_error(r));
        rgrun_destroy(r);
        return 1;
    }
    rg_result res;
    if (rgrun_result(r, &res) != RG_OK) {
        fprintf(stderr, "shear: no result\n");
        rgrun_destroy(r);
        return 1;
    }
    printf("state %s\n", res.state);
    printf("theta/T %.4f +- %.4f (Maxwellian closure %.4f)\n",
           res.theta_over_T.mean, res.theta_over_T.err,
           rgc_theta_over_T_theory(c.p.kappa, c.p.beta));
    printf("Lambda %.4f +- %.4f\n", res.Lambda.mean, res.Lambda.err);
    rgrun_destroy(r);
    return 0;
}
