# A gait's virtual constraints q_d(θ) and nominal torques u_ff(θ) against the phase θ.
#
# Variables (gnuplot -e "name=value; ..."):
#   datafile   profile.csv (theta, s, q_h1..q_p1 [rad], u_stance_hip..u_stance_knee [N·m])
#   outfile    picture to write (PNG)
#   plottitle  title
#   dir        folder of this script, with a trailing slash

if (!exists("dir")) dir = ""
if (!exists("plottitle")) plottitle = "gait"
load dir."common.gp"
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 1000,800 font "sans,11" noenhanced
} else {
  set terminal png size 1000,800 noenhanced
}
set output outfile
set datafile separator ","
set key outside right top
set grid
set multiplot layout 2,1 title plottitle
set ylabel "q_d [rad]"
plot for [c=3:7] datafile using 1:c with lines lw 2 title columnheader(c)
set xlabel "theta [rad]"
set ylabel "u_ff [N m]"
plot for [c=8:11] datafile using 1:c with lines lw 2 title columnheader(c)
unset multiplot
set output
