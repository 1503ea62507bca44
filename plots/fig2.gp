# fig2.gp -- Fig. 2 of Gayen & Alam (2008), at beta = 0 and N = N. Cell-wise mean fields
# (the box cut into equal cells holding about ten particles each, as in the paper):
#   main panel        P(phi): distribution of the local volume fraction phi of the cells,
#                     one curve per e (hist_phi.tsv). A cell holding n particles has
#                     phi = n dphi with dphi = (pi/6) d^3 / V_cell = phi_mean * cells / N, so phi
#                     is discrete; where the file's bins are narrower than dphi (most are then
#                     empty), each occupied bin is one n and is drawn at n dphi with density
#                     count / (total * dphi).
#   upper-right inset P(theta/<theta>): distribution of the cells' rotational temperature
#                     theta scaled by its mean <theta> over the same cells (hist_theta.tsv).
#   lower-right inset theta/(theta + T) against beta for each e (table: theta_over_T_cell = r
#                     -> r/(1+r), errors propagated), and the theory of Lun (1991) and
#                     Huthmann & Zippelius (1997), theta/T = kappa (1+beta)/(1+2 kappa-beta)
#                     (solid line).
#   two left panels   projected particle positions of e = e2snap (default: the last of elist,
#                     0.5 in the paper) in the xy (flow-gradient) and yz (gradient-vorticity)
#                     planes, from final.xyz (positions are the columns 2-4).
# Reads: table; runs/N<N>_e<e>_beta0/{hist_phi,hist_theta}.tsv for every e;
#        runs/N<N>_e<e2snap>_beta0/final.xyz
figw = 1350; figh = 820
load plots.'/common.gp'
if (!exists("e2snap")) e2snap = word(elist, ne)

file(i, name) = rundir(N, word(elist, i), b0).'/'.name

# ---------------------------------------------------------------- numbers from the data
array dphi[ne]; array phisum[ne]; array wbin[ne]; array thmean[ne]
do for [i=1:ne] {
    name = sprintf("N%d_e%s_beta%s", N, word(elist, i), b0)
    eval table_begin
    stats table using (strcol("point") eq name ? column("samples") : NaN) nooutput
    nsamp = STATS_max
    stats table using (strcol("point") eq name ? column("phi") : NaN) nooutput
    phimean = STATS_max
    eval table_end
    stats file(i, 'hist_phi.tsv') using 1:3 nooutput
    phisum[i] = STATS_sum_y                                  # cells x samples
    wbin[i] = (STATS_max_x - STATS_min_x) / (STATS_records - 1)
    dphi[i] = phimean * (phisum[i] / nsamp) / N              # phi of one particle in a cell
    stats file(i, 'hist_theta.tsv') using ($1 * $3):3 nooutput
    thmean[i] = STATS_sum_x / STATS_sum_y                    # mean theta over the cells
}
# x, y of a phi bin (see the header): snapped to n dphi when the bins are finer than dphi
phix(i, x, c) = (c <= 0) ? NaN : (wbin[i] < dphi[i]) ? dphi[i] * floor(x / dphi[i] + 0.5) : x
phiy(i, P, c) = (c <= 0) ? NaN : ((wbin[i] < dphi[i]) ? c / (phisum[i] * dphi[i]) : P)

# box side L of the snapshot run
eval table_begin
name = sprintf("N%d_e%s_beta%s", N, e2snap, b0)
stats table using (strcol("point") eq name ? column("L") : NaN) nooutput
Lbox = STATS_max
eval table_end
snap = rundir(N, e2snap, b0).'/final.xyz'

set multiplot
# ---------------------------------------------------------------- left: snapshots
eval main_fonts
set tics font font_inset
set xlabel font font_inset offset 0,0.5
set ylabel font font_inset offset 1,0
set title font font_inset offset 0,-0.6
unset key
set size ratio -1
set xrange [-Lbox/2:Lbox/2]; set yrange [-Lbox/2:Lbox/2]
tstep = (Lbox > 60) ? 25 : 10
set xtics tstep; set ytics tstep; set mxtics 1; set mytics 1
eval panel(0.07, 0.55, 0.29, 0.90)
set title sprintf("xy plane (e = %s, β = %s)", e2snap, b0)
set xlabel "x / d"; set ylabel "y / d"
plot snap every ::2 using 2:3 with points pt 7 ps snap_ps lc rgb snap_color
eval panel(0.07, 0.09, 0.29, 0.44)
set title sprintf("yz plane (e = %s, β = %s)", e2snap, b0)
set xlabel "y / d"; set ylabel "z / d"
plot snap every ::2 using 3:4 with points pt 7 ps snap_ps lc rgb snap_color
unset title
set size noratio
set xtics autofreq; set ytics autofreq; set mxtics 2; set mytics 2

# ---------------------------------------------------------------- main: P(phi)
eval panel(0.38, 0.10, 0.97, 0.90)
eval main_fonts
set xlabel "local volume fraction φ of a cell"
set ylabel "P(φ)"
set xrange [0:0.05]; set xtics 0.01
set yrange [0:*]
# the key in one row above the panel
set key at screen 0.675, screen 0.985 center top horizontal
plot for [i=1:ne] file(i, 'hist_phi.tsv') using (phix(i, $1, $3)):(phiy(i, $2, $3)) \
        with linespoints ls i dt 1 ps 1.0 title etitle(word(elist, i))

# ---------------------------------------------------------------- upper-right inset: P(theta/<theta>)
eval inset(0.72, 0.58, 0.955, 0.88)
eval inset_fonts
unset key
set xlabel "θ / <θ>"
set ylabel "P(θ / <θ>)"
set xrange [0:3.5]; set xtics 1
set yrange [0:*]; set ytics autofreq
plot for [i=1:ne] file(i, 'hist_theta.tsv') using ($1 / thmean[i]):($2 * thmean[i]) ls i dt 1 lw 1.5

# ---------------------------------------------------------------- lower-right inset: theta/(theta+T)
eval inset(0.72, 0.20, 0.955, 0.50)
set xlabel "β"
set ylabel "θ / (θ + T)"
set xrange [-1:1]; set xtics 1; set mxtics 4
set yrange [0:0.55]; set ytics 0.1
ratio(r) = r / (1 + r)
rerr(r, dr) = dr / (1 + r)**2
theory(b) = kappa * (1 + b) / (1 + 2 * kappa - b)
bsel(ev) = isrow(N, ev) ? column("beta") : NaN
eval table_begin
set samples 200
plot for [i=1:ne] table using (bsel(word(elist, i))):(ratio(column("theta_over_T_cell"))):(rerr(column("theta_over_T_cell"), cerr("theta_over_T_cell_err"))) \
        with yerrorbars ls i dt 1 ps 0.9, \
     ratio(theory(x)) ls 102
eval table_end
unset object 99
unset multiplot
