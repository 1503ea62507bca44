# fig3b.gp -- Fig. 3(b) of Gayen & Alam (2008): velocity distributions at beta = 0,
# N = N, e = 0.99 and 0.5 (override: -e "e3='0.9 0.5'").
#   main panel        rotational VDF P(Omega_z/sigma), log y; black dashed: Gaussian
#   lower inset       translational VDF P(C_x/sigma)
#   upper-right inset dP(Omega_z/sigma) = P - exp(-x^2/2) at low velocities (the paper
#                     notes a slight asymmetry of P(Omega_z) there at e = 0.5)
# To show another component change the block numbers (0 x, 1 y, 2 z, 3 pooled).
# Reads: runs/N<N>_e<e>_beta0/{vdf_C,vdf_Omega}.tsv
figw = 1250; figh = 700
load plots.'/common.gp'
vb = b0
mainfile = 'vdf_Omega.tsv'; mainblk = 2; mainlab = "Ω_z"
insfile  = 'vdf_C.tsv';     insblk  = 0; inslab  = "C_x"
load plots.'/vdf_panels.gp'
