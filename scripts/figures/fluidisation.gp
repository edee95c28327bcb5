# fluidisation.gp -- pressure drop across a bed of beads under a stepped inflow, in units of the
# bed's buoyant weight per area (nvs validate fluidisation). Reads dir/fluidisation.csv
# (superficial_velocity_m_s, pressure_drop_pa, pressure_drop_over_bed_weight); writes
# dir/fluidisation.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "superficial velocity U (m/s)"
set ylabel "pressure drop / bed weight per area"
set key bottom right
set yrange [0:*]
do for [t in "pngcairo svg"] {
  set terminal t size 640,480
  set output dir . "/fluidisation." . (t eq "svg" ? "svg" : "png")
  plot dir . "/fluidisation.csv" every ::1 using 1:3 with linespoints pt 7 lw 2 title "GD-CFD", \
       1 with lines dt 2 lc rgb "black" title "bed weight"
}
