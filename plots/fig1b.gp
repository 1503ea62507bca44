# fig1b.gp -- Fig. 1(b) of Gayen & Alam (2008):
#   <cos^2 Psi> = time average of Lambda(t) (cell-wise peculiar velocities, table column
#   Lambda_cell +- Lambda_cell_err) against the tangential restitution beta, one curve per e,
#   at N = N (main runs). The dot-dash line is 1/3, the molecular-gas value (no correlation).
#   Larger open symbols at beta = 0: the runs with N = Nlo (triangle) and N = Nhi
#   (circle with cross), which check the N-dependence; they are drawn dx = 0.035 left
#   and right of beta = 0 so that they do not hide the main points.
#   Points whose run reached no steady state (summary "steady": false; e = 1 at beta = +-1,
#   where nothing dissipates and T grows without bound) are drawn as open symbols.
# Reads: table (OUT/table.tsv) only.
figw = 1050; figh = 700
load plots.'/common.gp'

eval table_begin
cn = N; eval count_steady
set xlabel "tangential restitution β"
set ylabel "<cos^2 Ψ>"
set xrange [-1.05:1.05]
set xtics 0.5
set key outside right top vertical width -2 title sprintf("lines: N = %d", N)
set grid xtics ytics lc rgb "#e0e0e0" lw 1

# x of a selected row (NaN for the others): by N and e, and by steadiness
bx(n, ev)   = isrow(n, ev) ? column("beta") : NaN
# the N = Nlo and Nhi points (all at beta = 0) are drawn dx to the left / right for legibility
dx = 0.035
bxlo(ev) = isrow(Nlo, ev) ? column("beta") - dx : NaN
bxhi(ev) = isrow(Nhi, ev) ? column("beta") + dx : NaN
bxs(n, ev)  = (isrow(n, ev) && steady(0))  ? column("beta") : NaN
bxu(n, ev)  = (isrow(n, ev) && !steady(0)) ? column("beta") : NaN

plot \
  for [i=1:ne] table using (bx(N, word(elist,i))):(column("Lambda_cell")) smooth unique ls i title etitle(word(elist,i)), \
  for [j=1:ns] table using (bxs(N, word(elist,sidx[j]))):(column("Lambda_cell")):(cerr("Lambda_cell_err")) \
      with yerrorbars ls sidx[j] dt 1 notitle, \
  for [j=1:nu] table using (bxu(N, word(elist,uidx[j]))):(column("Lambda_cell")):(cerr("Lambda_cell_err")) \
      with yerrorbars ls uidx[j] dt 1 pt eptopen(uidx[j]) notitle, \
  for [i=1:ne] table using (bxlo(word(elist,i))):(column("Lambda_cell")):(cerr("Lambda_cell_err")) \
      with yerrorbars ls i dt 1 pt pt_Nlo ps ps_Nlo lw 1.5 notitle, \
  for [i=1:ne] table using (bxhi(word(elist,i))):(column("Lambda_cell")):(cerr("Lambda_cell_err")) \
      with yerrorbars ls i dt 1 pt pt_Nhi ps ps_Nhi lw 1.5 notitle, \
  for [i=1:ne] table using (bxhi(word(elist,i))):(column("Lambda_cell")) \
      with points ls i pt pt_Nhi_hatch ps ps_Nhi lw 1.5 notitle, \
  1.0/3 ls 101 title "1/3", \
  keyentry with points lc "black" pt pt_Nlo ps ps_Nlo*0.7 title sprintf("N = %d (β = 0)", Nlo), \
  keyentry with points lc "black" pt pt_Nhi ps ps_Nhi*0.7 title sprintf("N = %d (β = 0, ⊕)", Nhi), \
  keyentry with points lc "black" pt 6 ps 1.3 title "open: no steady state"
eval table_end
