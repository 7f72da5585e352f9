# Animated GIF of a walk: one frame of `datafile` (frames.dat written by triprtd_simulate)
# per picture, in world coordinates, with equal axis scales.
#
# Variables, set with gnuplot -e "name=value; ...":
#   datafile  frames.dat: frames as index blocks, columns x [m], y [m], colour index, t [s]
#   outfile   GIF to write
#   nframes   number of index blocks in datafile
#   delay     time between pictures [1/100 s]
#   xmin, xmax, ymin, ymax   plot range [m]
#   width, height            picture size [px]
#   dir       folder of this script (for common.gp), with a trailing slash
#   face_x, face_top   optional: a trip obstacle's face [m] (drawn as a thin board)

if (!exists("dir")) dir = ""
load dir."common.gp"
@LegColours

set terminal gif animate delay delay loop 0 optimize size width,height noenhanced
set output outfile

# Ranges go inline in the plot command: a global "set yrange" would also filter the
# one-column stats that reads each frame's time.
set size ratio -1
set xlabel "x [m]"
set ylabel "y [m]"
set grid lc rgb "#e0e0e0"
set key top left
set object 1 rect from xmin, ymin to xmax, 0 fc rgb "#d9d2c3" fs solid 1.0 noborder behind
if (exists("face_x")) {
  set object 2 rect from face_x - 0.012, 0 to face_x, face_top fc rgb "#8b1a1a" fs solid 0.8 noborder front
}

do for [i = 0:nframes - 1] {
  stats datafile index i using 4 nooutput
  set title sprintf("t = %.2f s", STATS_min)
  plot [xmin:xmax] [ymin:ymax] 0 with lines lc rgb "#6b5b3e" lw 2 notitle, \
       datafile index i using 1:2:3 with linespoints lc variable pt 7 ps 0.6 notitle, \
       keyentry with lines lt 1 title "prosthesis leg", \
       keyentry with lines lt 2 title "intact leg"
}
set output
