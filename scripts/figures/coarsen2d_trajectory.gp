# coarsen2d_trajectory.gp -- one realisation of the 2D cone model against time: heights, cell areas
# and, for two heaps, their separation (the two-heap approach of issue 3).
#
# Usage:  gnuplot -e "dir='/abs/folder'; name='stem'" scripts/figures/coarsen2d_trajectory.gp
#
# Reads dir/name.csv (t,heap,x,y,h,area; rows grouped by time) and writes dir/name.png / .svg:
# three panels against t: the heights h of every heap and their cell areas (points, one colour per
# heap), and the apex distance
# between the first two heap ids (drawn only while both exist). A missing or empty file is
# reported on stderr and nothing is drawn.

if (!exists("dir")) dir = "."
if (!exists("name")) name = "trajectory"
set datafile separator ','
f = dir . "/" . name . ".csv"
rows = int(system(sprintf("tail -n +2 '%s' 2>/dev/null | grep -c '[^[:space:]]'", f)))
if (rows == 0) {
    print sprintf("coarsen2d_trajectory.gp: %s missing or without data rows, figure skipped", f)
} else {
    ids = system(sprintf("tail -n +2 '%s' | cut -d, -f2 | sort -n | uniq | tr '\\n' ' '", f))
    nids = words(ids)
    # separation of the first two ids, from the rows where both appear at one time
    sep = system(sprintf("tail -n +2 '%s' | awk -F, -v a=%s -v b=%s '$2==a{xa[$1]=$3;ya[$1]=$4} $2==b{xb[$1]=$3;yb[$1]=$4} END{for (t in xa) if (t in xb) printf \"%%s %%.17g\\n\", t, sqrt((xa[t]-xb[t])^2+(ya[t]-yb[t])^2)}' | sort -g", f, word(ids, 1), (nids > 1 ? word(ids, 2) : "-1")))
    set print $SEP
    print sep
    unset print
    do for [ext in "png svg"] {
        if (ext eq "png") { set terminal pngcairo size 1300,450 enhanced font "DejaVu Sans,13" } \
        else { set terminal svg size 1300,450 enhanced font "DejaVu Sans,14" background rgb "white" }
        set output dir . "/" . name . "." . ext
        set multiplot layout 1,3 title "2D cone model: one realisation"
        set grid lc rgb "#dddddd"
        set xlabel "t [L^2/C]"
        set key off
        set ylabel "height h"
        plot for [i = 1:nids] f every ::1 using 1:($2 == word(ids, i) + 0 ? $5 : NaN) with points pt 7 ps 0.6 title word(ids, i)
        set ylabel "cell area"
        plot for [i = 1:nids] f every ::1 using 1:($2 == word(ids, i) + 0 ? $6 : NaN) with points pt 7 ps 0.6 title word(ids, i)
        set ylabel sprintf("apex distance, heaps %s and %s", word(ids, 1), (nids > 1 ? word(ids, 2) : "-"))
        set datafile separator whitespace
        if (nids > 1) { plot $SEP using 1:2 with lines lw 2 lc rgb "#d62728" } else { plot 1/0 }
        set datafile separator ','
        unset multiplot
        unset output
    }
}
