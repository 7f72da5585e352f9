# Joint angles and torques against time, from trajectory.csv written by triprtd_simulate.
#
# Variables, set with gnuplot -e "name=value; ...":
#   datafile  trajectory.csv (comma separated, header row; q in columns 4-8, u in 14-17)
#   outfile   PNG to write
#   impacts   heel-strike times [s], separated by spaces (may be empty)
#   dir       folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
if (!exists("impacts")) impacts = ""
load dir."common.gp"

if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 1000,800 font "sans,10" noenhanced
} else {
  set terminal png size 1000,800 noenhanced
}
set output outfile
set datafile separator ","
set key outside right
# Fixed margins so that both panels share one time axis.
set lmargin at screen 0.08
set rmargin at screen 0.78
set grid
do for [k = 1:words(impacts)] {
  t_impact = word(impacts, k) + 0.0
  set arrow k from t_impact, graph 0 to t_impact, graph 1 nohead dt 2 lc rgb "#808080"
}

set multiplot layout 2,1 title "Joint trajectories (dashed: heel strikes)"
set ylabel "q [rad]"
set xlabel ""
plot for [c = 4:8] datafile using 1:c with lines lw 1.5 title columnheader(c)
set ylabel "u [N m]"
set xlabel "t [s]"
plot for [c = 14:17] datafile using 1:c with lines lw 1.5 title columnheader(c)
unset multiplot
set output
