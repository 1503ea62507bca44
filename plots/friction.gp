# friction.gp -- shared set-up of the friction study's figures (fric1.gp ... fric4.gp,
# `roughgas paper --study friction`), loaded right after common.gp:
#     load plots.'/common.gp'; load plots.'/friction.gp'
# It adds to common.gp's interface the variable
#   mulist   the values of mu, as typed in the point names ('0 0.05 0.1 0.2 0.5 inf')
# and reads blist as the values of beta0 (one column of panels each), elist as the e
# (one colour and symbol each, as in the paper's figures).
#
# The mu axis: log10(mu) for 0 < mu < inf; mu = 0 is drawn one mugap to the left of the
# smallest positive mu and mu = inf one mugap to the right of the largest finite one,
# each at a tic labelled "0" / "∞", with a gap mark "≈" on the axis on either side.
# mu = inf is the constant-beta model of the 2008 paper (beta = beta0).

if (!exists("mulist")) mulist = '0 0.05 0.1 0.2 0.5 inf'
nmu = words(mulist)
nb = words(blist)
font_xmu = sprintf("%s,%d", fontname, fontsize - 2)   # the mu tics, closer together than most
if (!exists("mugap")) mugap = 0.45         # decades between an end and the log axis

# the log axis' finite positive ends
mulo = 1e300; muhi = -1e300
do for [i=1:nmu] {
    w = word(mulist, i)
    if (w ne "inf" && w + 0 > 0) {
        mulo = (w + 0 < mulo) ? w + 0 : mulo
        muhi = (w + 0 > muhi) ? w + 0 : muhi
    }
}
if (mulo > muhi) { mulo = 0.1; muhi = 1 }
xmu0 = log10(mulo) - mugap
xmuinf = log10(muhi) + mugap
# x of a mu as written in table.tsv's mu column ("inf", or a number)
mux(s) = (s eq "inf") ? xmuinf : ((s + 0 <= 0) ? xmu0 : log10(s + 0))
# the axis: range, tics at every mu of the list, the gap marks
mu_axis = 'set xrange [xmu0 - 0.15 : xmuinf + 0.15]; set xtics () font font_xmu; unset mxtics; do for [i=1:nmu] { w = word(mulist, i); set xtics add ((w eq "inf" ? "∞" : w) mux(w)) }; set label 90 "≈" at first (xmu0 + log10(mulo)) / 2, graph 0 center front; set label 91 "≈" at first (log10(muhi) + xmuinf) / 2, graph 0 center front'
mu_axis_off = 'unset label 90; unset label 91'

# rows of table.tsv at N, e = ev and beta0 = bv (use inside `using`)
isrowb(ev, bv) = (column("N") == N && abs(column("e") - ev) < 1e-6 && abs(column("beta") - bv) < 1e-6)
mx(ev)  = isrowb(ev, cb) ? mux(strcol("mu")) : NaN
mxs(ev) = (isrowb(ev, cb) && steady(0))  ? mux(strcol("mu")) : NaN
mxu(ev) = (isrowb(ev, cb) && !steady(0)) ? mux(strcol("mu")) : NaN
# the e with steady / unsteady points at beta0 = cb, as index lists sidx[1..ns],
# (jj and the first entries set, because gnuplot evaluates the point type of an empty
# `for [jj=1:0]` clause once all the same)
# uidx[1..nu] into elist (an empty subset would make gnuplot warn); between table_begin
# and table_end
count_steady_b = 'ns = 0; nu = 0; jj = 1; sidx[1] = 1; uidx[1] = 1; do for [ci=1:ne] { cs = 0; cu = 0; stats table using (isrowb(word(elist, ci), cb) ? (steady(0) ? (cs = cs + 1) : (cu = cu + 1)) : 0, 0) nooutput; if (cs > 0) { ns = ns + 1; sidx[ns] = ci }; if (cu > 0) { nu = nu + 1; uidx[nu] = ci } }'

# panel placement: nb columns, nrow rows, the key in a column on the right
if (!exists("nrow")) nrow = 2
fx0 = 0.095; fx1 = 0.79; fgap = 0.095; fy0 = 0.09; fy1 = 0.95; fvgap = 0.085
pw = (fx1 - fx0 - (nb - 1) * fgap) / nb
ph = (fy1 - fy0 - (nrow - 1) * fvgap) / nrow
cell(j, k) = panel(fx0 + (j - 1) * (pw + fgap), fy1 - k * ph - (k - 1) * fvgap, fx0 + (j - 1) * (pw + fgap) + pw, fy1 - (k - 1) * ph - (k - 1) * fvgap)

# One row k of panels (one per beta0) of yv(0) +- ye(0) against mu, y label ylab:
# lines through every point of an e, filled symbols with error bars where the run was
# steady, open ones where it was not. Define yv, ye, ylab and k, then  eval mu_row
# the clauses of a row's plot: the steady and the unsteady symbols only where there are
# any (gnuplot still reads an empty `for [jj=1:0]` clause's data, and warns)
pl_lines = 'for [i=1:ne] table using (mx(word(elist,i))):(yv(0)) smooth unique ls i title etitle(word(elist,i))'
pl_steady = ', for [jj=1:ns] table using (mxs(word(elist,sidx[jj]))):(yv(0)):(ye(0)) with yerrorbars ls sidx[jj] dt 1 notitle'
pl_unsteady = ', for [jj=1:nu] table using (mxu(word(elist,uidx[jj]))):(yv(0)):(ye(0)) with yerrorbars ls uidx[jj] dt 1 pt eptopen(uidx[jj]) notitle'
pl_keys = ', keyentry with points lc "black" pt 6 ps 1.3 title "open: not steady", keyentry with lines lc "white" title "∞: constant β"'
mu_row = 'do for [j=1:nb] { cb = word(blist, j) + 0; eval count_steady_b; eval cell(j, k); eval mu_axis; set ylabel ylab; set title sprintf("β0 = %s", word(blist, j)) offset 0,-0.5; set xlabel (k == nrow ? "friction coefficient μ" : ""); if (j == 1 && k == 1) { set key at screen 0.805, screen 0.95 top left Left reverse vertical samplen 2 title sprintf("N = %d", N) } else { unset key }; eval "plot " . pl_lines . (ns > 0 ? pl_steady : "") . (nu > 0 ? pl_unsteady : "") . pl_keys; eval mu_axis_off }'
