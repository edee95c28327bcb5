# channel.gp -- the velocity profile at 3/4 of a plane channel's length against Poiseuille's
# parabola (nvs validate channel). Reads dir/channel.csv (z_m, u_m_s, u_poiseuille_m_s); writes
# dir/channel.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "u (m/s)"
set ylabel "z (m)"
set key bottom right
do for [t in "pngcairo svg"] {
  set terminal t size 640,480
  set output dir . "/channel." . (t eq "svg" ? "svg" : "png")
  plot dir . "/channel.csv" every ::1 using 3:1 with lines lw 2 title "Poiseuille", \
       "" every ::1 using 2:1 with points pt 7 title "gas solver"
}
