# Where the robustness trials landed, one panel per K̄h: X_T, X_R(k_p*) at the nominal onset,
# and the TRIP-RTD heel strikes of the nominal-onset trials, the perturbed onsets and the
# held-out humans.
#
# Variables, set with gnuplot -e "name=value; ...":
#   prefix     data files prefix: prefix.N.target.csv, prefix.N.reach.csv (x,y, closed) and
#              prefix.N.points.csv (x,y,kind: 0 nominal onset, 1 perturbed onset, 2 held-out
#              human, 3 unsound), N = 1..panels
#   titles     text file, one panel title per line
#   panels     number of panels (1-4)
#   outfile    PNG to write
#   dir        folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
load dir."common.gp"
cols = (panels > 1) ? 2 : 1
rows = (panels > 2) ? 2 : 1
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 700*cols,560*rows font "sans,9" noenhanced
} else {
  set terminal png size 700*cols,560*rows noenhanced
}
set output outfile
set datafile separator ","
set multiplot layout rows,cols title "Heel strikes of the robustness trials over X_T and X_R(k_p*)"
set xlabel "p_sw,x - p_com,x at heel strike [m]"
set ylabel "v_com,x per unit tau [m]"
set grid
set key bottom right font ",8"
set style fill transparent solid 0.4 noborder
do for [i=1:panels] {
  set title system(sprintf("sed -n '%dp' '%s'", i, titles))
  f = sprintf("%s.%d", prefix, i)
  plot f.".target.csv" using 1:2 skip 1 with lines lw 2 lc rgb "#2a9d3a" title "X_T", \
       f.".reach.csv" using 1:2 skip 1 with filledcurves closed lc rgb "#e377c2" notitle, \
       f.".reach.csv" using 1:2 skip 1 with lines lw 1.5 lc rgb "#9c2a72" title "X_R(k_p*), nominal onset", \
       f.".points.csv" using 1:($3==0?$2:1/0) skip 1 with points pt 7 ps 0.5 lc rgb "#303030" title "nominal onset", \
       f.".points.csv" using 1:($3==1?$2:1/0) skip 1 with points pt 6 ps 0.7 lc rgb "#1f77b4" title "perturbed onset", \
       f.".points.csv" using 1:($3==2?$2:1/0) skip 1 with points pt 2 ps 0.7 lc rgb "#ff7f0e" title "held-out human", \
       f.".points.csv" using 1:($3==3?$2:1/0) skip 1 with points pt 3 ps 1.2 lc rgb "#d62728" title "unsound (fell, planned knee)"
}
unset multiplot
