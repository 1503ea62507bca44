/*
 * flatness.c - the flatness of one configuration (see flatness.h).
 *
 * No memory is obtained.
 */
#include "flatness.h"

#include <math.h>

void rga_flatness3(int N, const rg_vec3 *X, double F[4])
{
    double s[3] = {0, 0, 0}, m2[3] = {0, 0, 0}, m4[3] = {0, 0, 0};
    int n = 0;
    for (int i = 0; i < N; i++) {
        if (!rgv_isfinite(X[i])) continue;
        s[0] += X[i].x;
        s[1] += X[i].y;
        s[2] += X[i].z;
        n++;
    }
    if (n < 2) {
        for (int a = 0; a < 4; a++) F[a] = (double)NAN;
        return;
    }
    for (int a = 0; a < 3; a++) s[a] /= n;
    for (int i = 0; i < N; i++) {
        if (!rgv_isfinite(X[i])) continue;
        double d[3] = {X[i].x - s[0], X[i].y - s[1], X[i].z - s[2]};
        for (int a = 0; a < 3; a++) {
            double d2 = d[a] * d[a];
            m2[a] += d2;
            m4[a] += d2 * d2;
        }
    }
    F[3] = 0.0;
    for (int a = 0; a < 3; a++) {
        F[a] = m2[a] > 0.0 ? (m4[a] / n) / ((m2[a] / n) * (m2[a] / n)) : (double)NAN;
        F[3] += F[a] / 3.0;
    }
}
