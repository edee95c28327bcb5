# chladni_gravity.gp -- DEM particle positions on a resonating plate against the cycle-averaged
# theory (validation case chladni_gravity; thesis Fig. 6.5).
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; t_end='5'" scripts/figures/chladni_gravity.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   positions.csv  x0,y0,x_dem,y_dem,x_theory,y_theory
#       one row per bead: start point (x0, y0), position reached in the DEM run (x_dem, y_dem)
#       and position predicted by the theory (x_theory, y_theory) [m]; the start points are an
#       n x n grid (n = sqrt(number of rows)), the rows sorted by y0 then x0 (row-major with x
#       fastest)
#
# t_end (optional, a number or a string holding one, as nvs passes it) is the simulated time [s]
# for the title "DEM against theory after <t_end> s"; without it the title leaves the time out.
#
# and writes into the same folder:
#
#   chladni_gravity.png / chladni_gravity.svg
#       start points as small light-grey open circles, the theory's positions as blue filled dots
#       joined to their neighbours along the rows and the columns of the grid (the deformed grid,
#       like chladni_predict.gp), and the DEM positions as red crosses on top; x and y to the same
#       scale, over the region of all the points; the key below the plot.
#
# A missing file or one without data rows is reported on stderr and nothing is drawn. A row count
# that is not a square is reported and the points drawn without the grid (a thin line from each
# start point to its predicted position instead).

if (!exists("dir")) dir = "."

set datafile separator ','
set encoding utf8

# a string quoted for the shell, so that file names with a ' in them still work in system()
shq(s) = "'" . shq_body(s) . "'"
shq_body(s) = (shq_at = strstrt(s, "'")) == 0 ? s : s[1:shq_at - 1] . "'\\''" . shq_body(s[shq_at + 1:])
ndata(f) = int(system(sprintf("tail -n +2 %s 2>/dev/null | grep -c '[^[:space:]]'", shq(f))))

fontname = "DejaVu Sans"
# the output path goes through the variable out_path rather than into the command text, so that
# quotes in dir cannot break the command
set_out(name, ext) = (out_path = sprintf("%s/%s.%s", dir, name, ext), \
    sprintf("set terminal %s size 900,950 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
# a finite value (NaN, as from a "nan" in the file, and infinities stay out of the ranges)
fin(v) = (v == v && abs(v) < 1e300)

plot_title = exists("t_end") ? sprintf("DEM against theory after %g s", t_end + 0.0) : "DEM against theory"

f_pos = dir . "/positions.csv"
nrows = ndata(f_pos)
if (nrows == 0) {
    print sprintf("chladni_gravity.gp: %s missing or without data rows, figure skipped", f_pos)
} else {
    ngrid = int(floor(sqrt(nrows) + 0.5))
    if (ngrid * ngrid != nrows) {
        print sprintf("chladni_gravity.gp: the %d rows of %s are not an n x n grid, drawn without the grid", \
                      nrows, f_pos)
        ngrid = 0
    }

    # pre-pass: theory positions into arrays (for the grid lines) and the range of all points
    array PX[nrows]; array PY[nrows]
    xmin = 1e300; xmax = -1e300; ymin = 1e300; ymax = -1e300; k = 0
    span(x, y) = (fin(x) && fin(y)) ? (xmin = min(xmin, x), xmax = max(xmax, x), \
                                       ymin = min(ymin, y), ymax = max(ymax, y), 0) : 0
    keep(x0, y0, xd, yd, xt, yt) = (k = k + 1, PX[k] = xt, PY[k] = yt, \
                                    span(x0, y0) + span(xd, yd) + span(xt, yt))
    set table $SCAN separator comma
    plot f_pos every ::1 using (keep($1, $2, $3, $4, $5, $6)):(0) with table
    unset table

    if (xmin > xmax) {
        print sprintf("chladni_gravity.gp: %s has no finite position, figure skipped", f_pos)
    } else {
        if (ngrid > 0) {
            # the deformed grid of the theory: one block per grid row, then one per grid column
            # (lines join the points of a block only)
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

        # start points, theory (dots and grid lines), DEM
        set style line 1 pt 6 ps 0.8 lw 1 lc rgb "#aaaaaa"
        set style line 2 pt 7 ps 0.6 lc rgb "#1f4fb4"
        set style line 3 lw 1.2 lc rgb "#6f8fd0"
        set style line 4 pt 2 ps 0.9 lw 1.8 lc rgb "#d62728"

        # a margin of 4 % of the larger extent (at least 1 mm, for a single bead) around the points
        pad = max(0.04 * max(xmax - xmin, ymax - ymin), 1e-3)

        do for [ext in "png svg"] {
            eval set_out("chladni_gravity", ext)
            set title plot_title
            # equal scales, so that the displacements are seen in their true directions
            set size ratio -1
            set xrange [xmin - pad : xmax + pad]
            set yrange [ymin - pad : ymax + pad]
            set xlabel "x [m]"
            set ylabel "y [m]"
            set format x "%g"; set format y "%g"
            set grid xtics ytics lc rgb "#eeeeee" lw 1
            # below the plot: the points fill the whole region
            set key bmargin center horizontal maxrows 1 samplen 1.5 width 0
            set bmargin 6
            # start points first, then the theory, and the DEM on top
            if (ngrid > 0) {
                plot f_pos every ::1 using 1:2 with points ls 1 title "start", \
                     $GRIDLINES using 1:2 with lines ls 3 title "theory grid", \
                     f_pos every ::1 using 5:6 with points ls 2 title "theory", \
                     f_pos every ::1 using 3:4 with points ls 4 title "DEM"
            } else {
                plot f_pos every ::1 using 1:2 with points ls 1 title "start", \
                     f_pos every ::1 using 1:2:($5 - $1):($6 - $2) with vectors nohead ls 3 lw 0.8 \
                         title "theory displacement", \
                     f_pos every ::1 using 5:6 with points ls 2 title "theory", \
                     f_pos every ::1 using 3:4 with points ls 4 title "DEM"
            }
            unset output
        }
    }
}
