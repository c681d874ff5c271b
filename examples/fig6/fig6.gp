# The paper's Figure 6 layout from two estimate files of wg2-replay (columns t, tau_d1, tau_d2,
# tau_fri1, tau_fri2, tau_int1, tau_int2, fault): joints in rows, (a) original and (b) simplified
# friction models in columns; -tau_d (the disturbance the NDO estimates, friction when the user
# applies nothing) against the friction model. Variables: original, simplified, output_file.
set terminal pngcairo size 1800, 700 enhanced font "Sans,10" linewidth 1.2
set output output_file
set datafile separator comma
set grid lc rgb "#dddddd"
set key top right opaque box lc rgb "#bbbbbb" samplen 2
set xlabel "time (s)"
set multiplot layout 2, 2 title "NDO estimate against the friction model, no user torque (paper Fig. 6)" font "Sans,12"
array files[2] = [original, simplified]
array names[2] = ["(a) original friction model", "(b) simplified friction model"]
do for [j = 1:2] {
  do for [f = 1:2] {
    set title sprintf("Joint %d, %s", j, names[f])
    set ylabel sprintf("joint %d torque (N m)", j)
    plot files[f] using 1:(-column(1 + j)) skip 1 with lines lw 1.0 lc rgb "#1f77b4" title "estimated torque (-tau_{d})", \
         files[f] using 1:(column(3 + j)) skip 1 with lines lw 1.6 lc rgb "#d62728" title "friction model"
  }
}
unset multiplot
