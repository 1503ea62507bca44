# common.gp -- shared set-up for the figure scripts of roughgas (Gayen & Alam, PRL 100, 2008).
#
# Every figN.gp script loads this file first:   load plots.'/common.gp'
# It expects the variables of the fixed interface (given with gnuplot -e "..."):
#   plots   this directory            runs   OUT/runs (one directory per point)
#   table   OUT/table.tsv             outbase OUT/figures/figXX (no extension)
#   fmt     'png' or 'svg'            N, Nlo, Nhi   main / small / large N
#   kappa   reduced moment of inertia elist, blist  e and beta values, as typed
# A script may set  figw, figh  (canvas size in pixels) before loading this file.
#
# EDIT STYLES HERE: fonts, canvas size, the colour and symbol of each e, reference lines.

set encoding utf8

# ---------------------------------------------------------------- interface defaults
# (so that a script can also be run by hand with fewer -e settings)
if (!exists("fmt"))   fmt   = 'png'
if (!exists("kappa")) kappa = 0.4
if (!exists("elist")) elist = '1 0.99 0.9 0.7 0.5'
if (!exists("blist")) blist = '-0.999 -0.75 -0.5 -0.25 0 0.25 0.5 0.75 1'
if (!exists("N"))     N     = 8000
if (!exists("Nlo"))   Nlo   = 4000
if (!exists("Nhi"))   Nhi   = 16000
N = int(N + 0); Nlo = int(Nlo + 0); Nhi = int(Nhi + 0); kappa = kappa + 0.0

# ---------------------------------------------------------------- terminal, fonts, size
if (!exists("figw")) figw = 900          # pixels (png) / points (svg)
if (!exists("figh")) figh = 720
fontname  = "DejaVu Sans"
fontsize  = 15                           # main panels: tics, labels, key
insetsize = 12                           # insets
font_main  = sprintf("%s,%d", fontname, fontsize)
font_inset = sprintf("%s,%d", fontname, insetsize)

if (fmt eq 'svg') {
    set terminal svg size figw, figh font font_main enhanced dynamic background rgb 'white' linewidth 1.3
} else {
    set terminal pngcairo size figw, figh font font_main enhanced background rgb 'white' linewidth 1.5
}
set output outbase.'.'.fmt

# ---------------------------------------------------------------- colours and symbols per e
# The i-th value of elist gets colour ecolor[i], symbol ept[i] and line style ls i,
# in every figure (fig3 looks its two e values up in elist, so colours agree).
# Okabe-Ito colour-blind safe palette; cycled if elist has more than 8 values.
array ecolor[8] = ["#0072B2", "#D55E00", "#009E73", "#E69F00", "#9E3D8F", "#56B4E9", "#000000", "#F0C000"]
array ept[8]    = [7, 5, 9, 13, 11, 15, 3, 1]   # filled circle, square, triangle up, diamond, triangle down, pentagon
# the open version of the symbol of the i-th e (marks runs without a steady state)
eptopen(i) = (ept[(i-1) % 8 + 1] >= 4) ? ept[(i-1) % 8 + 1] - 1 : ept[(i-1) % 8 + 1]
ne = words(elist)
do for [i=1:ne] {
    k = (i-1) % 8 + 1
    # the first e (e = 1 in the paper) is drawn thick and dashed, as in the paper's Fig. 1(b)
    lwi = (i == 1) ? 2.5 : 1.8
    dti = (i == 1) ? 2 : 1
    set style line i lc rgb ecolor[k] pt ept[k] ps 1.3 lw lwi dt dti
}

# reference lines
set style line 100 lc rgb "black"   lw 2.0 dt 2              # Gaussian exp(-x^2/2)
set style line 101 lc rgb "black"   lw 1.5 dt (12,6,2,6)     # 1/3 (molecular gas), dot-dash
set style line 102 lc rgb "black"   lw 2.0 dt 1              # theory (solid)
set style line 103 lc rgb "#909090" lw 1.0 dt 1              # zero line
set style line 104 lc rgb "#505050" lw 1.5 dt 3              # alpha = 2 (Gaussian tail)
# symbols for the N = Nlo and N = Nhi runs at beta = 0 (Fig. 1b): larger, open,
# triangle and circle-with-cross ("hatched circle") in the colour of their e
pt_Nlo = 8;  ps_Nlo = 2.6
pt_Nhi = 6;  ps_Nhi = 2.6;  pt_Nhi_hatch = 1   # circle, with a + drawn over it
# snapshot points (Fig. 2)
snap_color = "#202020"; snap_ps = 0.2

# NaN, from a file ("nan") or from a filter in `using` (x ? y : NaN), counts as a missing
# point: it is skipped and lines join the points on either side (instead of breaking)
set datafile missing NaN
set style data lines
set key opaque box lc rgb "#c0c0c0" samplen 2.5 spacing 1.1
set border lw 1.2
set tics front
set mxtics 2; set mytics 2

# ---------------------------------------------------------------- helpers
# run directory of a point:  rundir(N, "0.5", "0")  ->  runs/N8000_e0.5_beta0
rundir(n, es, bs) = sprintf("%s/N%d_e%s_beta%s", runs, int(n), es, bs)

# position (1..ne) of the value v in elist (0 if absent); colours of a given e
eidx_(v, i) = (i > ne) ? 0 : (abs(word(elist, i) + 0 - v) < 1e-9 ? i : eidx_(v, i+1))
eidx(v) = eidx_(v + 0, 1)
ecol(v)  = ecolor[(eidx(v) - 1) % 8 + 1]
# the word of a list whose value is v, as typed (e.g. "0" or "0.0"); "" if absent
findw_(lst, v, i) = (i > words(lst)) ? "" : (abs(word(lst, i) + 0 - v) < 1e-9 ? word(lst, i) : findw_(lst, v, i+1))
findword(lst, v) = findw_(lst, v + 0, 1)
# the beta of the paper's beta = 0 and beta = -0.999 panels, as typed in blist
b0 = findword(blist, 0)
bsm = findword(blist, -0.999); if (bsm eq "") bsm = word(blist, 1)   # else the smoothest beta given
etitle(es) = "e = ".es

# rows of table.tsv: select by N and e (use inside `using`, e.g. (isrow(N,0.5) ? column("beta") : NaN))
isrow(n, ev) = (column("N") == n && abs(column("e") - ev) < 1e-6)
# an error column, 0 where the run could not give one ("NA": e.g. tail fits of
# too few samples), so that the point is still drawn
cerr(name) = (strcol(name) eq "NA" || strcol(name) eq "" ? 0 : column(name))
steady(dummy) = (strcol("steady") eq "true")   # summary key "steady": false for e = 1, beta = +-1 (heating)
# reading table.tsv: tab separated, first line names the columns. eval these around table plots.
table_begin = 'set datafile separator tab; set datafile columnheaders'
table_end   = 'set datafile separator whitespace; unset datafile columnheaders'
# The e values that have steady / unsteady runs at N = cn, as index lists
# sidx[1..ns] and uidx[1..nu] into elist: plotting a subset that turns out
# empty would make gnuplot warn ("no valid points"), so the scripts loop
# over these instead (call between table_begin and table_end).
array sidx[16]; array uidx[16]
count_steady = 'ns = 0; nu = 0; do for [ci=1:ne] { cs = 0; cu = 0; stats table using (isrow(cn, word(elist, ci)) ? (steady(0) ? (cs = cs + 1) : (cu = cu + 1)) : 0, 0) nooutput; if (cs > 0) { ns = ns + 1; sidx[ns] = ci }; if (cu > 0) { nu = nu + 1; uidx[nu] = ci } }'

# ---------------------------------------------------------------- panel placement (multiplot)
# place the next graph's plotting area at screen coordinates (x0,y0)-(x1,y1)
panel(x0, y0, x1, y1) = sprintf("set lmargin at screen %g; set rmargin at screen %g; set bmargin at screen %g; set tmargin at screen %g", x0, x1, y0, y1)
# the same for an inset, with a white background that also covers its tic labels
# (padding: left, bottom, right, top in screen units)
inset_pad = "0.075 0.075 0.012 0.012"
inset(x0, y0, x1, y1) = panel(x0, y0, x1, y1) . sprintf("; set object 99 rectangle from screen %g,%g to screen %g,%g behind fc rgb 'white' fs solid 1.0 noborder", x0 - word(inset_pad,1), y0 - word(inset_pad,2), x1 + word(inset_pad,3), y1 + word(inset_pad,4))
# fonts: inset_fonts before an inset, main_fonts before a main panel
inset_fonts = 'set tics font font_inset; set xlabel font font_inset offset 0,0.5; set ylabel font font_inset offset 1.5,0; set key font font_inset; set title font font_inset'
main_fonts  = 'set tics font font_main; set xlabel font font_main offset 0,0; set ylabel font font_main offset 0,0; set key font font_main'
