# The obstacle trip over time, from trajectory.csv written by triprtd_simulate or the stumbles
# stage: the obstacle's horizontal force on the swing toe (λx ≤ 0: it only pushes) and the
# trunk pitch q_h1 (negative is forward).
#
# Variables, set with gnuplot -e "name=value; ...":
#   datafile  trajectory.csv (comma separated, header row; q_h1 in column 4, toe_force_x in 28)
#   outfile   PNG to write
#   marks     times of the catch, the release and the heel strikes [s], separated by spaces
#   t_end     right end of the time axis [s]
#   dir       folder of this script (for common.gp), with a trailing slash

if (!exists("dir")) dir = ""
if (!exists("marks")) marks = ""
load dir."common.gp"

if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 900,650 font "sans,10" noenhanced
} else {
  set terminal png size 900,650 noenhanced
}
set output outfile
set datafile separator ","
set lmargin at screen 0.1
set rmargin at screen 0.95
set grid
set xrange [0:t_end]
do for [k = 1:words(marks)] {
  t_mark = word(marks, k) + 0.0
  set arrow k from t_mark, graph 0 to t_mark, graph 1 nohead dt 2 lc rgb "#808080"
}
set multiplot layout 2,1 title "The obstacle trip (dashed: catch, release, heel strikes)"
set ylabel "force on the toe [N]"
plot datafile using 1:28 every ::1 with lines lw 1.5 lc rgb "#8b1a1a" title "obstacle, horizontal (λx)"
set xlabel "t [s]"
set ylabel "trunk pitch q_h1 [rad]"
plot datafile using 1:4 every ::1 with lines lw 1.5 lc rgb "#1f4e79" title "trunk (negative: forward)"
unset multiplot
set output
