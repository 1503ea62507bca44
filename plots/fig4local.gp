# fig4local.gp -- beyond Fig. 4 of Gayen & Alam (2008): the local exponent
#   a(x) = d ln(-ln P) / d ln x
# of the pooled, cell-wise VDFs (x in units of sigma, P normalised to P(0) = 1 by the
# fit of the core, the normalisation of the tail fits), for each e at beta = -0.999
# (left) and beta = 1 (right); C on top, Omega below. Where P = exp(-gamma x^alpha)
# holds a(x) is flat and equal to alpha; a fit over a window averages a(x) over it.
#   dotted line a = 2: a Gaussian.  Open symbols: runs without a steady state.
#   Error bars: counting errors of coarse bins of 0.25 sigma with >= 100 counts
#   (successive configurations are correlated, so they are somewhat too small).
# Reads: OUT/figures/fig4local.tsv (written by roughgas paper before the figures:
# columns what beta e x slope err steady).
figw = 1200; figh = 900
load plots.'/common.gp'
locdata = runs.'/../figures/fig4local.tsv'

set datafile separator tab; set datafile columnheaders
xlo = 0.8; xhi = 6.2
isloc(w, b, ev) = (strcol("what") eq w && strcol("beta") eq b && abs(column("e") - ev) < 1e-6 && column("x") >= xlo && column("x") <= xhi)
# the rows of one panel and e, steady (s = 1) or not (s = 0); NaN elsewhere
locx(w, b, ev, s) = (isloc(w, b, ev) && column("steady") == s) ? column("x") : NaN

# the e (indices into elist) with steady rows, sx[1..nsx], and unsteady ones,
# ux[1..nux], in one panel: plotting an empty subset would make gnuplot warn
array sx[16]; array ux[16]
do for [i=1:16] { sx[i] = 1; ux[i] = 1 }   # defined even where a loop below is empty
panel_rows = 'nsx = 0; nux = 0; do for [ci=1:ne] { cs = 0; cu = 0; stats [*:*] [*:*] locdata using (isloc(word(W,iw), word(B,ib), word(elist,ci)) ? (column("steady") == 1 ? (cs = cs + 1) : (cu = cu + 1)) : 0, 0) nooutput; if (cs > 0) { nsx = nsx + 1; sx[nsx] = ci }; if (cu > 0) { nux = nux + 1; ux[nux] = ci } }'
W = "C Omega"; B = "-0.999 1"

set multiplot
set xrange [xlo:xhi]; set xtics 1
set yrange [*:*]   # autoscaled: short runs scatter widely
set grid xtics ytics lc rgb "#e8e8e8"
eval main_fonts
do for [iw=1:2] { do for [ib=1:2] {
    x0 = (ib == 1) ? 0.08 : 0.55; x1 = x0 + 0.42
    y0 = (iw == 1) ? 0.55 : 0.08; y1 = y0 + 0.40
    eval panel(x0, y0, x1, y1)
    set xlabel (iw == 2) ? "x = |velocity| / σ" : ""
    set ylabel (ib == 1) ? sprintf("d ln(−ln P) / d ln x  (%s)", (iw == 1) ? "C" : "Ω") : ""
    set label 1 sprintf("%s, β = %s", (iw == 1) ? "C" : "Ω", word(B, ib)) at graph 0.03, graph 0.93 left front
    if (iw == 1 && ib == 2) {
        # the key in two columns below the points: the y range reaches lower
        set key bottom left maxrows 4 samplen 1 width -3 reverse Left title sprintf("N = %d", N)
        set offsets 0, 0, 0, graph 0.3
    } else {
        unset key
        set offsets 0, 0, 0, 0
    }
    eval panel_rows
    # the plot command made up piece by piece (an empty `plot for` still warns)
    pl = ''
    do for [j=1:nsx] {
        pl = pl . sprintf("locdata using (locx(word(W,%d), word(B,%d), word(elist,%d), 1)):(column('slope')):(column('err')) with yerrorbars ls %d title etitle(word(elist,%d)), ", iw, ib, sx[j], sx[j], sx[j])
    }
    do for [j=1:nux] {
        pl = pl . sprintf("locdata using (locx(word(W,%d), word(B,%d), word(elist,%d), 0)):(column('slope')):(column('err')) with yerrorbars ls %d pt eptopen(%d) title etitle(word(elist,%d)).' (open)', ", iw, ib, ux[j], ux[j], ux[j], ux[j])
    }
    eval "plot " . pl . "2 ls 104 title '2 (Gaussian)'"
} }
unset multiplot
set datafile separator whitespace; unset datafile columnheaders
