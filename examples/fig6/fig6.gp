# The paper's Figure 6 layout from the simulated log (wg2-simulate: true friction in columns
# tau_fri1, tau_fri2) and two estimate files of wg2-replay (columns t, tau_d1, tau_d2, tau_fri1,
# tau_fri2, tau_int1, tau_int2, fault): joints in rows, (a) original and (b) simplified friction
# models in columns. With no user torque the disturbance the NDO estimates is friction alone, so
# -tau_d_hat is drawn against the friction model at the measured dq and against the true friction
# of the simulation. A joint's two panels share their y-range. Variables: log, original, simplified,
# output_file.
set terminal pngcairo size 2000, 760 enhanced font "Sans,10" linewidth 1.2
set output output_file
set datafile separator comma
set datafile columnheaders
set grid lc rgb "#dddddd"
# The legend above the data, never over it (the title's blank line makes room for the first row's).
set key outside top center horizontal maxrows 1 box lc rgb "#bbbbbb" samplen 3
set autoscale xfix
set xlabel "time (s)"
array files[2] = [original, simplified]
array names[2] = ["(a) original friction model (eqs 10-11)", "(b) simplified friction model (eqs 12-13)"]

# Per joint, the range of every curve of both panels, with a 5% margin.
array y_low[2]
array y_high[2]
do for [j = 1:2] {
  low = 1e300; high = -1e300
  stats log using (column(sprintf("tau_fri%d", j))) nooutput
  low = STATS_min < low ? STATS_min : low; high = STATS_max > high ? STATS_max : high
  do for [f = 1:2] {
    stats files[f] using (-column(sprintf("tau_d%d", j))) nooutput
    low = STATS_min < low ? STATS_min : low; high = STATS_max > high ? STATS_max : high
    stats files[f] using (column(sprintf("tau_fri%d", j))) nooutput
    low = STATS_min < low ? STATS_min : low; high = STATS_max > high ? STATS_max : high
  }
  y_low[j] = low - 0.05 * (high - low); y_high[j] = high + 0.05 * (high - low)
}

set multiplot layout 2, 2 title "NDO estimate of the friction against the friction model and the true friction, simulated WG2 with no user torque (paper Fig. 6)\n" font "Sans,12"
do for [j = 1:2] {
  do for [f = 1:2] {
    set title sprintf("Joint %d, %s", j, names[f])
    set ylabel sprintf("joint %d torque (N m)", j)
    set yrange [y_low[j]:y_high[j]]
    plot files[f] using "t":(column(sprintf("tau_fri%d", j))) with lines lw 1.6 dt 2 lc rgb "#d62728" \
           title "friction model at the measured dq", \
         files[f] using "t":(-column(sprintf("tau_d%d", j))) with lines lw 1.0 lc rgb "#1f77b4" \
           title "NDO estimate -τ̂_{d}", \
         log using "t":(column(sprintf("tau_fri%d", j))) with lines lw 1.2 lc rgb "#111111" \
           title "true friction (simulated)"
  }
}
unset multiplot
