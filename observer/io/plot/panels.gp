# Panels of time series for the commands' --plot (observer/io/plot.cc). gnuplot 5.4, pngcairo terminal.
# The command prepends the definitions this script reads:
#   data_file, output_file, plot_title, xlabel_text   strings
#   rows, cols, panels                                layout and panel count
#   panel_title[p], panel_ylabel[p]                   per panel
#   panel_lines[p], panel_points[p]                   the panel's data columns drawn as lines and as
#                                                     points, each a string of column numbers in
#                                                     drawing order ("" for none)
#   panel_ymin[p], panel_ymax[p]                      the panel's y-range (equal: autoscale)
#   panel_marked[p]                                   1 when the panel marks points (a sparse grid)
#   series_name[c - 1], series_color[c - 1]           legend and colour of data column c (column 1 is
#   series_width[c - 1], series_dash[c - 1]           time); line width, dash type (1 solid, 2 dashed),
#   series_point_size[c - 1]                          size of the points marked on a line (0: none)
# The data file is CSV with one header line; column 1 is time [s]. Lines are drawn first, in order,
# then the points over them: measured data stay visible over the curves fitted or compared to them.
# A panel with marked points gets a margin around them, so that the extreme ones show whole.
set terminal pngcairo size 1100 * cols, 360 * rows enhanced font "Sans,10" linewidth 1.2
set output output_file
set datafile separator comma
set grid lc rgb "#dddddd"
# The legend above the data, never over it (the title's blank second line makes room for the first
# row's legends); the time axis exactly as long as the data.
set key outside top center horizontal box lc rgb "#bbbbbb" samplen 3
set autoscale xfix
set xlabel xlabel_text
set multiplot layout rows, cols title plot_title . "\n" font "Sans,12"
do for [p = 1:panels] {
  set title panel_title[p]
  set ylabel panel_ylabel[p]
  if (panel_ymin[p] < panel_ymax[p]) { set yrange [panel_ymin[p]:panel_ymax[p]] } else { set autoscale y }
  if (panel_marked[p]) { set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05 } else { set offsets 0, 0, 0, 0 }
  if (strlen(panel_points[p]) == 0) {
    plot for [c in panel_lines[p]] data_file using 1:(column(int(c))) skip 1 \
         with linespoints pt 7 ps series_point_size[int(c) - 1] lw series_width[int(c) - 1] \
         dt series_dash[int(c) - 1] lc rgb series_color[int(c) - 1] \
         title series_name[int(c) - 1]
  } else {
    if (strlen(panel_lines[p]) == 0) {
      plot for [c in panel_points[p]] data_file using 1:(column(int(c))) skip 1 \
           with points pt 7 ps 0.6 lc rgb series_color[int(c) - 1] title series_name[int(c) - 1]
    } else {
      plot for [c in panel_lines[p]] data_file using 1:(column(int(c))) skip 1 \
           with linespoints pt 7 ps series_point_size[int(c) - 1] lw series_width[int(c) - 1] \
           dt series_dash[int(c) - 1] lc rgb series_color[int(c) - 1] \
           title series_name[int(c) - 1], \
           for [c in panel_points[p]] data_file using 1:(column(int(c))) skip 1 \
           with points pt 7 ps 0.6 lc rgb series_color[int(c) - 1] title series_name[int(c) - 1]
    }
  }
}
unset multiplot
