/*
 * yprofile.c - profiles across a walled gas (yprofile.h).
 *
 * Per bin and batch, the raw sums: the count; sum m v; sum m v_a v_b (xx yy
 * zz xy xz yz); sum w; sum E_rot = I w^2 / 2; sum m v_y v^2 / 2; sum v_y
 * E_rot; the collisional momentum transfer sum r_a J_b f (nine components)
 * and energy transfer sum f r_y heat, f the share of the bin; sum m; sum
 * d^3. With unit masses and diameters every product by m or d^3 is exact,
 * so that one species of unit spheres gets the sums of counts. Every
 * column follows from them and the bin's own mean velocity, so that the
 * peculiar parts (T, the kinetic heat flux, the collisional energy carried
 * relative to the local flow, heat - u.J) need no second pass.
 */
#include "yprofile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum {
    S_N = 0, S_V = 1, S_VV = 4, S_W = 10, S_EROT = 13, S_Q3 = 14, S_QR = 15,
    S_PC = 16, S_HC = 25, S_M = 26, S_D3 = 27
};
#define NSUM_UNIT 26 /* the sums before S_M */

static const char *const cols[] = {
    "n", "phi", "u_x", "u_y", "u_z", "T", "T_xx", "T_yy", "T_zz", "T_xy",
    "theta", "omega_x", "omega_y", "omega_z", "P_xx", "P_yy", "P_zz",
    "P_xy", "q_y"};
#define NCOL (sizeof cols / sizeof cols[0])

rgyp *rgyp_create(int nb, double y0, double H, double LX, double LZ,
                  double I, long nexpect)
{
    rgyp *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    *p = (rgyp){nb,   y0,   H, LX, LZ, I, nexpect > 0 ? nexpect : 1,
                0,    NULL, {0}, {0}};
    p->sum = calloc((size_t)RGYP_NBATCH * (size_t)nb * RGYP_NSUM,
                    sizeof *p->sum);
    if (!p->sum) {
        free(p);
        return NULL;
    }
    return p;
}

void rgyp_destroy(rgyp *p)
{
    if (!p) return;
    free(p->sum);
    free(p);
}

static int batch_of(const rgyp *p, long k)
{
    long b = k * RGYP_NBATCH / p->nexpect;
    return b >= RGYP_NBATCH ? RGYP_NBATCH - 1 : (int)b;
}

static double *bin_sums(rgyp *p, int batch, int b)
{
    return p->sum + ((size_t)batch * (size_t)p->nb + (size_t)b) * RGYP_NSUM;
}

static int bin_of(const rgyp *p, double y)
{
    int b = (int)floor((y - p->y0) / p->H * p->nb);
    return b < 0 ? 0 : b >= p->nb ? p->nb - 1 : b;
}

void rgyp_add_sample(rgyp *p, int N, const rg_vec3 *r, const rg_vec3 *v,
                     const rg_vec3 *w, const double *mass,
                     const double *inertia, const double *diam, double dt)
{
    int batch = batch_of(p, p->nsample);
    p->tb[batch] += dt;
    p->nsb[batch]++;
    p->nsample++;
    for (int i = 0; i < N; i++) {
        double *s = bin_sums(p, batch, bin_of(p, r[i].y));
        rg_vec3 u = v[i];
        double m = mass ? mass[i] : 1.0, I = inertia ? inertia[i] : p->I;
        double d = diam ? diam[i] : 1.0;
        double er = 0.5 * I * rgv_norm2(w[i]), v2 = 0.5 * rgv_norm2(u);
        s[S_N] += 1.0;
        s[S_M] += m;
        s[S_D3] += d * d * d;
        s[S_V] += m * u.x;
        s[S_V + 1] += m * u.y;
        s[S_V + 2] += m * u.z;
        s[S_VV] += m * u.x * u.x;
        s[S_VV + 1] += m * u.y * u.y;
        s[S_VV + 2] += m * u.z * u.z;
        s[S_VV + 3] += m * u.x * u.y;
        s[S_VV + 4] += m * u.x * u.z;
        s[S_VV + 5] += m * u.y * u.z;
        s[S_W] += w[i].x;
        s[S_W + 1] += w[i].y;
        s[S_W + 2] += w[i].z;
        s[S_EROT] += er;
        s[S_Q3] += m * u.y * v2;
        s[S_QR] += u.y * er;
    }
}

void rgyp_add_transfer(rgyp *p, double yi, rg_vec3 rij, rg_vec3 J,
                       double heat)
{
    int batch = batch_of(p, p->nsample);
    double yj = yi - rij.y, lo = yi < yj ? yi : yj, hi = yi < yj ? yj : yi;
    double r[3] = {rij.x, rij.y, rij.z}, j[3] = {J.x, J.y, J.z};
    double h = p->H / p->nb, span = hi - lo;
    int b0 = bin_of(p, lo), b1 = bin_of(p, hi);
    for (int b = b0; b <= b1; b++) {
        /* the share of the segment's height in bin b (all of it in one
         * bin when the segment is level) */
        double f = 1.0;
        if (span > 0.0) {
            double a = p->y0 + b * h, e = a + h;
            if (b == 0) a = -HUGE_VAL;
            if (b == p->nb - 1) e = HUGE_VAL;
            double top = hi < e ? hi : e, bot = lo > a ? lo : a;
            f = top > bot ? (top - bot) / span : 0.0;
        }
        if (f == 0.0) continue;
        double *s = bin_sums(p, batch, b);
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) s[S_PC + 3 * x + y] += f * r[x] * j[y];
        s[S_HC] += f * r[1] * heat;
    }
}

/* The columns of one bin from sums s over nsamp samples and a time tau. */
static void columns(const rgyp *p, const double *s, double nsamp, double tau,
                    double out[NCOL])
{
    double Vb = p->LX * p->LZ * p->H / p->nb, c = s[S_N];
    for (size_t k = 0; k < NCOL; k++) out[k] = (double)NAN;
    if (!(nsamp > 0.0)) return;
    double n = c / (nsamp * Vb);
    out[0] = n;
    out[1] = s[S_D3] / (nsamp * Vb) * M_PI / 6.0;
    double pc[9];
    for (int k = 0; k < 9; k++) pc[k] = tau > 0.0 ? s[S_PC + k] / (Vb * tau) : (double)NAN;
    if (c > 0.0) {
        /* u the momentum's mean velocity; T_ab = (sum m v_a v_b - M u_a
         * u_b) / count, M = sum m (M / count is 1 for unit masses) */
        double M = s[S_M], mc = M / c;
        double u[3] = {s[S_V] / M, s[S_V + 1] / M, s[S_V + 2] / M};
        double txx = s[S_VV] / c - mc * u[0] * u[0],
               tyy = s[S_VV + 1] / c - mc * u[1] * u[1];
        double tzz = s[S_VV + 2] / c - mc * u[2] * u[2];
        double txy = s[S_VV + 3] / c - mc * u[0] * u[1];
        for (int k = 0; k < 3; k++) out[2 + k] = u[k];
        out[5] = (txx + tyy + tzz) / 3.0;
        out[6] = txx, out[7] = tyy, out[8] = tzz, out[9] = txy;
        out[10] = 2.0 * s[S_EROT] / (3.0 * c);
        for (int k = 0; k < 3; k++) out[11 + k] = s[S_W + k] / c;
        out[14] = n * txx + pc[0];
        out[15] = n * tyy + pc[4];
        out[16] = n * tzz + pc[8];
        /* the x momentum that crosses planes of constant y: r_y J_x (a
         * wall contact's arm has no x part, so the symmetrised form would
         * halve its share in the bins at the walls) */
        out[17] = n * txy + pc[3];
        /* sum m C_y C^2/2 + C_y E_rot from the raw sums, C = v - u */
        double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        double Syv[3] = {s[S_VV + 3], s[S_VV + 1], s[S_VV + 5]}; /* v_y v_a */
        double vyvu = Syv[0] * u[0] + Syv[1] * u[1] + Syv[2] * u[2];
        double su = s[S_V] * u[0] + s[S_V + 1] * u[1] + s[S_V + 2] * u[2];
        double half_v2 = 0.5 * (s[S_VV] + s[S_VV + 1] + s[S_VV + 2]);
        double qk = s[S_Q3] - vyvu + 0.5 * u2 * s[S_V + 1] + s[S_QR] -
                    u[1] * (half_v2 - su + 0.5 * u2 * M + s[S_EROT]);
        double qc = tau > 0.0 ? (s[S_HC] - (u[0] * s[S_PC + 3] + u[1] * s[S_PC + 4] +
                                           u[2] * s[S_PC + 5])) /
                                    (Vb * tau)
                              : (double)NAN;
        out[18] = qk / (nsamp * Vb) + qc;
    }
}

/* bin b's sums over the batches k0 .. k1 - 1 */
static void sums_of(const rgyp *p, int b, int k0, int k1, double *s,
                    double *nsamp, double *tau)
{
    memset(s, 0, RGYP_NSUM * sizeof *s);
    *nsamp = *tau = 0.0;
    for (int q = k0; q < k1; q++) {
        const double *x = p->sum + ((size_t)q * (size_t)p->nb + (size_t)b) * RGYP_NSUM;
        for (int m = 0; m < RGYP_NSUM; m++) s[m] += x[m];
        *nsamp += (double)p->nsb[q];
        *tau += p->tb[q];
    }
}

/* bin b's columns over the batches k0 .. k1 - 1 and their errors from
 * those batches' scatter */
static void bin_table(const rgyp *p, int b, int k0, int k1, double val[NCOL],
                      double err[NCOL])
{
    double s[RGYP_NSUM], ns, tau, x[NCOL], m1[NCOL] = {0}, m2[NCOL] = {0};
    sums_of(p, b, k0, k1, s, &ns, &tau);
    columns(p, s, ns, tau, val);
    int nbat = 0;
    for (int k = k0; k < k1; k++) {
        sums_of(p, b, k, k + 1, s, &ns, &tau);
        if (!(ns > 0.0)) continue;
        columns(p, s, ns, tau, x);
        nbat++;
        for (size_t c = 0; c < NCOL; c++) {
            m1[c] += x[c];
            m2[c] += x[c] * x[c];
        }
    }
    for (size_t c = 0; c < NCOL; c++) {
        if (nbat < 2) {
            err[c] = NAN;
            continue;
        }
        double mean = m1[c] / nbat, var = m2[c] / nbat - mean * mean;
        err[c] = sqrt((var > 0.0 ? var : 0.0) * nbat / (nbat - 1.0) / nbat);
    }
}

int rgyp_write(const rgyp *p, FILE *f)
{
    fprintf(f, "y");
    for (size_t c = 0; c < NCOL; c++) fprintf(f, "\t%s\t%s_err", cols[c], cols[c]);
    fputc('\n', f);
    for (int b = 0; b < p->nb; b++) {
        double val[NCOL], err[NCOL];
        bin_table(p, b, 0, RGYP_NBATCH, val, err);
        fprintf(f, "%.6g", (b + 0.5) * p->H / p->nb);
        for (size_t c = 0; c < NCOL; c++)
            fprintf(f, "\t%.8g\t%.3g", val[c], err[c]);
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

int rgyp_value(const rgyp *p, int b, const char *name, double *val,
               double *err)
{
    return rgyp_value_half(p, -1, b, name, val, err);
}

int rgyp_value_half(const rgyp *p, int half, int b, const char *name,
                    double *val, double *err)
{
    int k0 = half == 1 ? RGYP_NBATCH / 2 : 0;
    int k1 = half == 0 ? RGYP_NBATCH / 2 : RGYP_NBATCH;
    for (size_t c = 0; c < NCOL; c++)
        if (strcmp(cols[c], name) == 0) {
            double v[NCOL], e[NCOL];
            bin_table(p, b, k0, k1, v, e);
            *val = v[c];
            *err = e[c];
            return 0;
        }
    return -1;
}

size_t rgyp_state_len(const rgyp *p)
{
    return 1 + 2 * RGYP_NBATCH + (size_t)RGYP_NBATCH * (size_t)p->nb * RGYP_NSUM;
}

size_t rgyp_state_len_unit(const rgyp *p)
{
    return 1 + 2 * RGYP_NBATCH + (size_t)RGYP_NBATCH * (size_t)p->nb * NSUM_UNIT;
}

void rgyp_state_get(const rgyp *p, double *out)
{
    out[0] = (double)p->nsample;
    for (int k = 0; k < RGYP_NBATCH; k++) {
        out[1 + k] = p->tb[k];
        out[1 + RGYP_NBATCH + k] = (double)p->nsb[k];
    }
    memcpy(out + 1 + 2 * RGYP_NBATCH, p->sum,
           (size_t)RGYP_NBATCH * (size_t)p->nb * RGYP_NSUM * sizeof *out);
}

int rgyp_state_set(rgyp *p, const double *in, size_t n)
{
    int unit = n == rgyp_state_len_unit(p);
    if (n != rgyp_state_len(p) && !unit) return -1;
    for (size_t k = 0; k < n; k++)
        if (!isfinite(in[k])) return -1;
    if (!(in[0] >= 0.0 && in[0] < 1e15)) return -1;
    p->nsample = (long)in[0];
    for (int k = 0; k < RGYP_NBATCH; k++) {
        p->tb[k] = in[1 + k];
        if (!(in[1 + RGYP_NBATCH + k] >= 0.0)) return -1;
        p->nsb[k] = (long)in[1 + RGYP_NBATCH + k];
    }
    const double *x = in + 1 + 2 * RGYP_NBATCH;
    if (!unit) {
        memcpy(p->sum, x,
               (size_t)RGYP_NBATCH * (size_t)p->nb * RGYP_NSUM * sizeof *p->sum);
        return 0;
    }
    for (size_t k = 0; k < (size_t)RGYP_NBATCH * (size_t)p->nb; k++) {
        double *s = p->sum + k * RGYP_NSUM;
        memcpy(s, x + k * NSUM_UNIT, NSUM_UNIT * sizeof *s);
        s[S_M] = s[S_D3] = s[S_N];
    }
    return 0;
}
