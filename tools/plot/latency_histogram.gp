# Histogram of stumble event → knee command latencies (one value per line, µs, 50 µs bins by
# gnuplot's smooth frequency), with the median and p99 marked.
#
# Variables, set with gnuplot -e "name=value; ...":
#   data     file of latencies [µs], one per line
#   out      PNG to write
#   series   label of the series (spaced, back_to_back)
#   median, p99  the series' median and p99 [µs] (marked)
#   dir      folder of this script (for common.gp), with a trailing slash (optional)

if (!exists("dir")) dir = ""
load dir."common.gp"
if (raster_terminal eq "pngcairo") {
  set terminal pngcairo size 800,420 font "sans,10" noenhanced
} else {
  set terminal png size 800,420 noenhanced
}
set output out
stats data using 1 nooutput
n = STATS_records
width = 50.0
bin(x) = width * floor(x / width) + width / 2.0
stats data using ($1 > 2 * p99 ? 1 : 0) nooutput
beyond = STATS_sum
set title sprintf("Stumble event to knee command, %s rounds (n = %d, median %.0f µs, p99 %.0f µs; %d beyond the axis)", \
                  series, n, median, p99, beyond)
set xlabel "latency [µs]"
set ylabel "rounds per 50 µs bin"
set grid ytics
set style fill solid 0.6 border -1
set boxwidth width
set arrow 1 from median, graph 0 to median, graph 1 nohead lc rgb "#1f77b4" lw 2
set arrow 2 from p99, graph 0 to p99, graph 1 nohead lc rgb "#d62728" lw 2 dt 2
set xrange [0:2 * p99]  # the tail beyond 2 × p99 is off the axis (the title says how many)
plot data using (bin($1)):(1.0) smooth frequency with boxes lc rgb "#7f7f7f" title "rounds", \
     NaN with lines lc rgb "#1f77b4" lw 2 title "median", \
     NaN with lines lc rgb "#d62728" lw 2 dt 2 title "p99"
