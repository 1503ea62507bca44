# fig3a.gp -- Fig. 3(a) of Gayen & Alam (2008): velocity distributions at beta = -0.999
# (nearly smooth spheres), N = N, e = 0.99 and 0.5 (override: -e "e3='0.9 0.5'").
#   main panel        translational VDF P(C_x/sigma), log y; black dashed: Gaussian
#   lower inset       rotational VDF P(Omega_z/sigma)
#   upper-right inset dP(C_x/sigma) = P - exp(-x^2/2) at low velocities
# To show another component change the block numbers (0 x, 1 y, 2 z, 3 pooled).
# Reads: runs/N<N>_e<e>_beta-0.999/{vdf_C,vdf_Omega}.tsv
figw = 1250; figh = 700
load plots.'/common.gp'
vb = bsm                                     # -0.999 as typed in blist
mainfile = 'vdf_C.tsv';     mainblk = 0; mainlab = "C_x"
insfile  = 'vdf_Omega.tsv'; insblk  = 2; inslab  = "Ω_z"
load plots.'/vdf_panels.gp'
