# packed_bed.gp -- pressure drop of gas through a fixed bed against Ergun's equation
# (nvs validate packed-bed). Reads dir/packed_bed.csv (superficial_velocity_m_s, pressure_drop_pa_per_m,
# ergun_pa_per_m, rel_error) and writes dir/packed_bed.png and .svg.
if (!exists("dir")) dir = "."
set datafile separator ","
set key top left
set xlabel "superficial velocity U (m/s)"
set ylabel "pressure drop per length (Pa/m)"
set logscale xy
do for [t in "pngcairo svg"] {
  set terminal t size 640,480
  set output dir . "/packed_bed." . (t eq "svg" ? "svg" : "png")
  plot dir . "/packed_bed.csv" every ::1 using 1:3 with lines lw 2 title "Ergun", \
       "" every ::1 using 1:2 with points pt 7 ps 1.2 title "GD-CFD"
}
