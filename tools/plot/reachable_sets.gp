# Reachable sets against the target set, like the paper's Fig. 2b.
#
# Variables, set with gnuplot -e "name=value; ...":
#   target     CSV x,y: X_T's vertices, closed
#   union      CSV x,y: the X_R polygon of every K̄p, one block each (blank-line separated)
#   chosen     CSV x,y: X_R at the chosen k_p*, closed
#   landings   CSV x,y,planned_x,planned_y: the trials' heel strikes and their desired ones
#   outfile    PNG to write
#   plottitle  title
#   dir        folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
load dir."common.gp"
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 900,700 font "sans,10" noenhanced
} else {
  set terminal png size 900,700 noenhanced
}
set output outfile
set datafile separator ","
set title plottitle
set xlabel "p_sw,x - p_com,x at heel strike [m]"
set ylabel "v_com,x per unit tau [m]"
set grid
set key outside right
set style fill transparent solid 0.15 noborder
plot union using 1:2 skip 1 with filledcurves closed lc rgb "#1f77b4" title "X_R over every K_p", \
     target using 1:2 skip 1 with lines lw 2 lc rgb "#2a9d3a" title "X_T", \
     chosen using 1:2 skip 1 with filledcurves closed fs transparent solid 0.5 lc rgb "#e377c2" title "X_R(k_p*)", \
     chosen using 1:2 skip 1 with lines lw 1 lc rgb "#9c2a72" notitle, \
     landings using 3:4 skip 1 with points pt 2 ps 0.8 lc rgb "#000000" title "desired heel strikes (fit at k_h, k_p*)", \
     landings using 1:2 skip 1 with points pt 7 ps 0.6 lc rgb "#d62728" title "trials' heel strikes"
