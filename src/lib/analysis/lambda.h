/*
 * lambda.h - the orientational correlation Lambda
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Orientational correlation, eq. (1) of the paper:
 * Lambda = (1/N') sum_i (C_i.Omega_i)^2 / (C_i^2 Omega_i^2) over the N'
 * particles where both vectors are finite and non-zero (NaN when N' = 0;
 * 1/3 for independent isotropic C and Omega). cos^2 Psi (range [0, 1]) and
 * cos Psi (range [-1, 1]) of those particles are added to cos2 and cosp
 * (each may be NULL); *nused (may be NULL) receives N'.
 */
#ifndef RG_LAMBDA_H
#define RG_LAMBDA_H

#include "hist.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

double rga_lambda(int N, const rg_vec3 *C, const rg_vec3 *Om, rga_hist *cos2,
                  rga_hist *cosp, int *nused);

RG_END_DECLS

#endif
