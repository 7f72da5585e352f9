# The swing foot's height over the stumble step after the release: the planner's reachable
# set on each τ-slice at the chosen k_p* (every k_h of K̄h, the motion within the slice
# included), the fitted trajectories of K̄h's ends and middle, the ground, and the obstacle's
# top on the slices where the foot may be at the face's plane.
#
# Variables, set with gnuplot -e "name=value; ...":
#   sets          CSV tau_lo,tau_hi,lower,upper,required,over_obstacle: one slice per row
#   paths         CSV tau,y_lo,y_mid,y_hi: the fitted foot height at K̄h's lo, mid, hi
#   top           the obstacle's top [m]; has_obstacle 1 to draw it
#   outfile       PNG to write
#   plottitle     title
#   dir           folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
load dir."common.gp"
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 900,520 font "sans,10" noenhanced
} else {
  set terminal png size 900,520 noenhanced
}
set output outfile
set datafile separator ","
set title plottitle
set xlabel "tau (0.5: release, 1: heel strike)"
set ylabel "swing foot height [m]"
set grid
set key outside right
set style fill transparent solid 0.3 border lc rgb "#1f77b4"
set xrange [0.5:1]
plot sets using (($1+$2)/2):(($3+$4)/2):1:2:3:4 skip 1 with boxxyerror lc rgb "#1f77b4" title "reachable set per slice", \
     sets using (($1+$2)/2):($6 > 0 ? $5 : 1/0):(($2-$1)/2) skip 1 with xerrorbars pt 0 lw 2 lc rgb "#d62728" title "obstacle's top (foot at the face)", \
     paths using 1:2 skip 1 with lines lw 1 lc rgb "#555555" title "fit at K_h low", \
     paths using 1:3 skip 1 with lines lw 2 lc rgb "#000000" title "fit at K_h middle", \
     paths using 1:4 skip 1 with lines lw 1 dt 2 lc rgb "#555555" title "fit at K_h high", \
     0 with lines lw 2 lc rgb "#2a9d3a" title "ground", \
     (has_obstacle ? top : 1/0) with lines lw 1 dt 3 lc rgb "#d62728" title "obstacle's top height"
