# Panels of time series for the commands' --plot (drivers/plot.cc). gnuplot 5.4, pngcairo terminal.
# The command prepends the definitions this script reads:
#   data_file, output_file, plot_title, xlabel_text   strings
#   rows, cols, panels                                layout and panel count
#   panel_title[p], panel_ylabel[p]                   per panel
#   panel_first[p], panel_count[p]                    the panel's data columns: first, how many
#   panel_ymin[p], panel_ymax[p]                      the panel's y-range (equal: autoscale)
#   series_name[c - 1]                                legend of data column c (column 1 is time)
# The data file is CSV with one header line; column 1 is time [s]. In each panel the first series
# is drawn first (the estimate or the measurement), the others over it (references), so that a
# reference stays visible over a noisy estimate.
set terminal pngcairo size 1100 * cols, 330 * rows enhanced font "Sans,10" linewidth 1.2
set output output_file
set datafile separator comma
set grid lc rgb "#dddddd"
# The legend beside the data, never over it; the time axis exactly as long as the data.
set key outside right top vertical box lc rgb "#bbbbbb" samplen 2
set autoscale xfix
set xlabel xlabel_text
set multiplot layout rows, cols title plot_title font "Sans,12"
array series_color[6] = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"]
do for [p = 1:panels] {
  set title panel_title[p]
  set ylabel panel_ylabel[p]
  if (panel_ymin[p] < panel_ymax[p]) { set yrange [panel_ymin[p]:panel_ymax[p]] } else { set autoscale y }
  first = panel_first[p]
  plot for [s = 0:panel_count[p] - 1] data_file using 1:(column(first + s)) skip 1 \
       with lines lw (s == 0 ? 1.0 : 1.6) lc rgb series_color[(s % 6) + 1] \
       title series_name[first - 1 + s]
}
unset multiplot
