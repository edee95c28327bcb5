# circulation.gp -- the Faraday circulation (nvs dem circulation --out; thesis Fig. 3.2): the mean
# displacement per cycle in each x-z bin as an arrow (drawn twice as long, as the thesis does),
# under the bed's surface at the last cycle. Reads dir/circulation.csv (x, z, dx, dz, samples) and
# dir/circulation_surface.csv (x, height); writes dir/circulation.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "x (mm)"
set ylabel "z (mm)"
set size ratio -1
# The box's width and the bed's height exactly, not the next tick (true lengths, so a wide plot).
set autoscale fix
set offsets 0, 0, 1, 1
set key outside top center horizontal
scale = 2.0
do for [t in "pngcairo svg"] {
  set terminal t size 1200,360
  set output dir . "/circulation." . (t eq "svg" ? "svg" : "png")
  plot dir . "/circulation.csv" every ::1 using ($1*1e3):($2*1e3):(scale*$3*1e3):(scale*$4*1e3) with vectors head filled size 0.3,20 lc rgb "#1f4e99" title "displacement per cycle (x2)", \
       dir . "/circulation_surface.csv" every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb "#b03020" title "surface"
}
