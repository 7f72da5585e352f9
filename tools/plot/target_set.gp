# A target set like the paper's Fig. 2a: labelled (k_h, k_p) samples and X_T.
#
# Variables, set with gnuplot -e "name=value; ...":
#   samples    CSV: x, y, success (1/0) — x = p_sw,x − p_com,x [m], y = v_com,x per unit τ [m]
#   hull       CSV: x, y of X_T's vertices, closed (first vertex repeated)
#   outfile    PNG to write
#   plottitle  title
#   dir        folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
load dir."common.gp"
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 800,650 font "sans,10" noenhanced
} else {
  set terminal png size 800,650 noenhanced
}
set output outfile
set datafile separator ","
set title plottitle
set xlabel "p_sw,x - p_com,x at heel strike [m]"
set ylabel "v_com,x per unit tau [m]"
set grid
set key outside right
plot samples using 1:($3 == 1 ? $2 : 1/0) skip 1 with points pt 7 ps 0.6 lc rgb "#2a9d3a" title "success", \
     samples using 1:($3 == 0 ? $2 : 1/0) skip 1 with points pt 2 ps 0.7 lc rgb "#d62728" title "fall", \
     hull using 1:2 skip 1 with lines lw 2 lc rgb "#1f3a93" title "X_T"
