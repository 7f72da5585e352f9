# Strobe picture of a walk: every frame of `datafile` (frames.dat written by
# triprtd_simulate) drawn at once, in world coordinates, with equal axis scales.
#
# Variables, set with gnuplot -e "name=value; ...":
#   datafile  frames.dat: frames as index blocks, columns x [m], y [m], colour index, t [s]
#   outfile   picture to write
#   format    'png' (default) or 'svg'
#   xmin, xmax, ymin, ymax   plot range [m] (ymin < 0 shows the ground)
#   width, height            picture size [px]
#   dir       folder of this script (for common.gp), with a trailing slash
#   face_x, face_top   optional: a trip obstacle's face [m] (drawn as a thin board)

if (!exists("format")) format = "png"
if (!exists("dir")) dir = ""
load dir."common.gp"
@LegColours

if (format eq "svg") {
  set terminal svg size width,height dynamic font "sans,12" noenhanced
} else {
  if (raster_terminal eq "pngcairo") {
    set terminal pngcairo size width,height font "sans,11" noenhanced
  } else {
    set terminal png size width,height noenhanced
  }
}
set output outfile

set size ratio -1
set xrange [xmin:xmax]
set yrange [ymin:ymax]
set xlabel "x [m]"
set ylabel "y [m]"
set grid front lc rgb "#e0e0e0"
set key top left opaque
set title "Stick-figure strobe"

# Ground: shaded half-plane below y = 0.
set object 1 rect from xmin, ymin to xmax, 0 fc rgb "#d9d2c3" fs solid 1.0 noborder behind
if (exists("face_x")) {
  set object 2 rect from face_x - 0.012, 0 to face_x, face_top fc rgb "#8b1a1a" fs solid 0.8 noborder front
}

plot 0 with lines lc rgb "#6b5b3e" lw 2 notitle, \
     datafile using 1:2:3 with lines lc variable lw 1.2 notitle, \
     keyentry with lines lt 1 title "prosthesis leg", \
     keyentry with lines lt 2 title "intact leg", \
     keyentry with lines lt 3 title "torso"
set output
