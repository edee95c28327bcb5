# chladni_predict.gp -- predicted particle positions on a resonating plate (thesis Fig. 6.5).
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; name='stem'; grid_n='15'" scripts/figures/chladni_predict.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   <name>.csv  x0,y0,x,y
#       one row per particle: start point (x0, y0) and predicted position (x, y) [m]
#
# grid_n > 0 says the rows are an n x n grid of start points, row-major with x fastest;
# grid_n = 0 (or unset) says the start points came from a file and have no order.
#
# and writes into the same folder:
#
#   <name>.png / <name>.svg
#       start points as small light-grey open circles and predicted positions as filled dots;
#       for a grid, the predicted positions joined to their neighbours along the rows and the
#       columns of the grid (the deformed grid, like the grid-line crossings of Fig. 6.5); else
#       a thin line from each start point to its predicted position. x and y to the same scale.
#
# A missing file or one without data rows is reported on stderr and nothing is drawn. A grid_n
# whose square is not the number of rows is reported and the points drawn as without a grid.

if (!exists("dir")) dir = "."
if (!exists("name")) name = "predict"
if (!exists("grid_n")) grid_n = "0"

set datafile separator ','
set encoding utf8

# a string quoted for the shell, so that file names with a ' in them still work in system()
shq(s) = "'" . shq_body(s) . "'"
shq_body(s) = (shq_at = strstrt(s, "'")) == 0 ? s : s[1:shq_at - 1] . "'\\''" . shq_body(s[shq_at + 1:])
ndata(f) = int(system(sprintf("tail -n +2 %s 2>/dev/null | grep -c '[^[:space:]]'", shq(f))))

fontname = "DejaVu Sans"
# the output path goes through the variable out_path rather than into the command text, so that
# quotes in dir or name cannot break the command
set_out(name, ext) = (out_path = sprintf("%s/%s.%s", dir, name, ext), \
    sprintf("set terminal %s size 900,900 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b

f_pred = dir . "/" . name . ".csv"
nrows = ndata(f_pred)
ngrid = int(grid_n + 0)
if (nrows == 0) {
    print sprintf("chladni_predict.gp: %s missing or without data rows, figure skipped", f_pred)
} else {
    if (ngrid > 0 && ngrid * ngrid != nrows) {
        print sprintf("chladni_predict.gp: grid_n = %d does not match the %d rows of %s, drawn without the grid", \
                      ngrid, nrows, f_pred)
        ngrid = 0
    }

    # pre-pass: predicted positions into arrays (for the grid lines) and the range of all points
    array PX[nrows]; array PY[nrows]
    xmin = 1e300; xmax = -1e300; ymin = 1e300; ymax = -1e300; k = 0
    keep(x0, y0, x, y) = (k = k + 1, PX[k] = x, PY[k] = y, \
        xmin = min(xmin, min(x0, x)), xmax = max(xmax, max(x0, x)), \
        ymin = min(ymin, min(y0, y)), ymax = max(ymax, max(y0, y)), 0)
    set table $SCAN separator comma
    plot f_pred every ::1 using (keep($1, $2, $3, $4)):(0) with table
    unset table

    if (ngrid > 0) {
        # the deformed grid: one block per grid row, then one per grid column (lines join the
        # points of a block only)
        set print $GRIDLINES
        do for [j = 0 : ngrid - 1] {
            do for [i = 1 : ngrid] { print sprintf("%.17g,%.17g", PX[j * ngrid + i], PY[j * ngrid + i]) }
            print ""
        }
        do for [i = 1 : ngrid] {
            do for [j = 0 : ngrid - 1] { print sprintf("%.17g,%.17g", PX[j * ngrid + i], PY[j * ngrid + i]) }
            print ""
        }
        unset print
    }

    # start points, predicted positions, and the lines (grid or start-to-prediction)
    set style line 1 pt 6 ps 0.8 lw 1 lc rgb "#aaaaaa"
    set style line 2 pt 7 ps 0.6 lc rgb "#1f4fb4"
    set style line 3 lw 1.2 lc rgb "#6f8fd0"

    # a margin of 4 % of the larger extent (at least 1 mm, for a single particle) around the points
    pad = max(0.04 * max(xmax - xmin, ymax - ymin), 1e-3)

    do for [ext in "png svg"] {
        eval set_out(name, ext)
        set title "predicted positions"
        # equal scales, so that the displacements are seen in their true directions
        set size ratio -1
        set xrange [xmin - pad : xmax + pad]
        set yrange [ymin - pad : ymax + pad]
        set xlabel "x [m]"
        set ylabel "y [m]"
        set format x "%g"; set format y "%g"
        set grid xtics ytics lc rgb "#eeeeee" lw 1
        # below the plot: the points fill the whole region
        set key bmargin center horizontal maxrows 1 samplen 2 width 2
        set bmargin 6
        # start points first, so that the predictions are drawn over them
        if (ngrid > 0) {
            plot f_pred every ::1 using 1:2 with points ls 1 title "start", \
                 $GRIDLINES using 1:2 with lines ls 3 title "predicted grid", \
                 f_pred every ::1 using 3:4 with points ls 2 title "predicted"
        } else {
            plot f_pred every ::1 using 1:2 with points ls 1 title "start", \
                 f_pred every ::1 using 1:2:($3 - $1):($4 - $2) with vectors nohead ls 3 lw 0.8 \
                     title "displacement", \
                 f_pred every ::1 using 3:4 with points ls 2 title "predicted"
        }
        unset output
    }
}
