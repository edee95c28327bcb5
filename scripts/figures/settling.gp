# settling.gp -- terminal velocities of a settling bead against its drag law's (nvs validate
# settling). Reads dir/settling.csv (case, terminal_velocity_m_s, expected_m_s, rel_error); writes
# dir/settling.png and .svg (case 0, 1, ... in the order of --closures).
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "case"
set ylabel "terminal velocity (m/s)"
set xtics 1
set offsets 0.5, 0.5, 0, 0
do for [t in "pngcairo svg"] {
  set terminal t size 640,480
  set output dir . "/settling." . (t eq "svg" ? "svg" : "png")
  plot dir . "/settling.csv" every ::1 using 1:3 with points pt 6 ps 2 title "drag law", \
       "" every ::1 using 1:2 with points pt 2 ps 2 title "GD-CFD"
}
