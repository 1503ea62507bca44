# walls.gp -- the profiles across a walled gas (roughgas plot DIR), from DIR/profile_y.tsv.
#   panel 1  number density n against the height y above the floor
#   panel 2  temperatures T, T_xx, T_yy and the spin temperature theta
#   panel 3  the mean velocity u_x (Couette flow) and u_y
#   panel 4  the pressure tensor P_yy, P_xy and the heat flux q_y
# Error bars are the file's (batches of samples).
# Variables (gnuplot -e): profile (the file), outbase (no extension), fmt ('png' or 'svg').
if (!exists("fmt")) fmt = 'png'
if (!exists("profile")) profile = 'profile_y.tsv'
if (!exists("outbase")) outbase = 'profile_y'
if (fmt eq 'svg') {
    set terminal svg size 1100,850 font "DejaVu Sans,13" background rgb 'white'
} else {
    set terminal pngcairo size 1100,850 font "DejaVu Sans,12"
}
set output outbase.'.'.fmt
set datafile separator "\t"
set datafile commentschars "#"
set key top right box opaque
set grid lc rgb '#dddddd'
set multiplot layout 2,2 title "profiles across the walled gas"
set xlabel "y (height above the floor, d)"
set ylabel "n (d^{-3})"
plot profile using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.6 title "n"
set ylabel "temperature"
plot profile using 1:12:13 with yerrorlines lw 2 pt 7 ps 0.6 title "T", \
     '' using 1:14:15 with yerrorlines lw 1 pt 5 ps 0.5 title "T_{xx}", \
     '' using 1:16:17 with yerrorlines lw 1 pt 9 ps 0.5 title "T_{yy}", \
     '' using 1:22:23 with yerrorlines lw 2 pt 11 ps 0.6 title "θ"
set ylabel "mean velocity"
set key top left
plot profile using 1:6:7 with yerrorlines lw 2 pt 7 ps 0.6 title "u_x", \
     '' using 1:8:9 with yerrorlines lw 1 pt 5 ps 0.5 title "u_y"
set ylabel "P, q"
set key center right
plot profile using 1:32:33 with yerrorlines lw 2 pt 7 ps 0.6 title "P_{yy}", \
     '' using 1:36:37 with yerrorlines lw 2 pt 5 ps 0.6 title "P_{xy}", \
     '' using 1:38:39 with yerrorlines lw 2 pt 9 ps 0.6 title "q_y"
unset multiplot
