/*
 * dsmc.h - an independent oracle for the engine: the homogeneous Boltzmann
 * equation of rough inelastic hard spheres solved by Direct Simulation
 * Monte Carlo (Bird's no-time-counter scheme on a majorant of the relative
 * speed). Plain C with its own random numbers and its own collision rule,
 * written from docs/physics.md alone; nothing is shared with src/.
 *
 * Units: d = m = 1, I = kappa / 4. The gas is spatially homogeneous with
 * number density n chosen so that n pi d^2 = 1: a pair (i, j) of the N
 * simulated particles collides at the rate |v_i - v_j| / N, so a particle
 * collides at nu = <|v_ij|> = 4 sqrt(T / pi) (Maxwellian), the dilute
 * (chi = 1) Boltzmann rate. Only ratios (theta/T) and the reduced shear
 * rate shear / nu are meant to be compared with the engine.
 *
 * Velocities are peculiar: under uniform shear flow (flow x, gradient y)
 * the free flight is dV_x/dt = -shear V_y (the Boltzmann equation of USF
 * in the frame moving with the local flow), and the colliding pair's
 * relative velocity is that of their peculiar velocities. Without shear,
 * dsmc_rescale keeps the cooling gas at a fixed T (the homogeneous cooling
 * state in scaled variables).
 */
#ifndef RG_TEST_DSMC_H
#define RG_TEST_DSMC_H

#include <stdint.h>

/* Contact law: normal restitution e, tangential restitution beta (beta0 of
 * a sticking contact when mu is finite), Coulomb coefficient mu (INFINITY:
 * constant beta), kappa = 4 I / (m d^2). */
typedef struct {
    double e, beta, mu, kappa;
} dsmc_law;

/* What one collision did, for the invariant checks. */
typedef struct {
    double gn_before, gn_after;   /* n.g before and after */
    double gt_before[3], gt_after[3];
    double dE;                    /* closed-form energy change (dsmc_collide) */
    int slid;                     /* 1: Walton's sliding branch */
} dsmc_event;

/* Apply the collision rule to spheres i and j touching with unit vector n
 * from j to i (v, w: velocity and spin, changed in place). The impulse form
 * of physics.md ("Beyond constant beta") for equal spheres; mu = INFINITY
 * always sticks, which is the constant-beta rule. ev may be NULL. */
void dsmc_collide(const dsmc_law *law, const double n[3], double vi[3],
                  double vj[3], double wi[3], double wj[3], dsmc_event *ev);

/* Random numbers: xoshiro256** seeded through splitmix64. */
typedef struct {
    uint64_t s[4];
} dsmc_rng;
void dsmc_rng_seed(dsmc_rng *r, uint64_t seed);
double dsmc_uniform(dsmc_rng *r); /* (0, 1) */
double dsmc_gauss(dsmc_rng *r);   /* standard normal */

typedef struct {
    int N;
    double *v, *w;        /* 3N each: peculiar velocities, spins */
    dsmc_law law;
    double shear;         /* 0: free cooling */
    double gmax;          /* majorant of |v_i - v_j| */
    double carry;         /* fractional candidate pair carried to the next step */
    double t;             /* time */
    double ncoll;         /* binary collisions so far */
    double nslid;         /* of them sliding (Walton) */
    long steps;
    dsmc_rng rng;
} dsmc;

/* N particles, Maxwellian velocities at temperature T0 and spins at theta0
 * (means removed). Returns 0, -1 when out of memory. */
int dsmc_init(dsmc *d, int N, const dsmc_law *law, double shear, double T0,
              double theta0, uint64_t seed);
void dsmc_free(dsmc *d);

/* Advance by dt: the shear's free flight, then the collisions of the step. */
void dsmc_step(dsmc *d, double dt);

/* T = <V.V>/3 and theta = I <(w - <w>)^2>/3, V about its mean. */
void dsmc_temps(const dsmc *d, double *T, double *theta);

/* Remove the mean velocity and multiply velocities and spins by
 * sqrt(T / T now): theta/T is unchanged, and the collisions' sequence in
 * collision count is the same (hard spheres have no energy scale). The
 * majorant follows. */
void dsmc_rescale(dsmc *d, double T);

#endif
