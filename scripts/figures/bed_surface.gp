# bed_surface.gp -- a shaken bed's surface against x and cycle (nvs dem surface --out): the height
# of the bed's top in each column, one row per cycle. Reads dir/surface_profiles.csv (cycle, t, x,
# height); writes dir/surface_spacetime.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set xlabel "x (mm)"
set ylabel "cycle"
set cblabel "surface height (mm)"
set view map
set palette rgbformulae 33,13,10
do for [t in "pngcairo svg"] {
  set terminal t size 800,500
  set output dir . "/surface_spacetime." . (t eq "svg" ? "svg" : "png")
  plot dir . "/surface_profiles.csv" every ::1 using ($3*1e3):1:($4*1e3) with points pt 5 ps 0.6 palette notitle
}
