# box_frame.gp -- the shaken box of thesis section 2.6.4 solved in its own frame (nvs validate
# box-frame): the largest gas speed and the pressure-gradient error over the measured period.
# Reads dir/box_frame.csv (time_s, max_gas_speed_m_s, pressure_gradient_rel_error); writes
# dir/box_frame.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "time (s)"
set ylabel "largest gas speed (m/s)"
set y2label "grad p error / (rho max|g - a|)"
set y2tics
set ytics nomirror
do for [t in "pngcairo svg"] {
  set terminal t size 640,480
  set output dir . "/box_frame." . (t eq "svg" ? "svg" : "png")
  plot dir . "/box_frame.csv" every ::1 using 1:2 with lines lw 2 title "gas speed", \
       "" every ::1 using 1:3 axes x1y2 with lines lw 1 title "pressure-gradient error"
}
