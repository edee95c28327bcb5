# chladni_field.gp -- cycle-averaged horizontal acceleration on a resonating plate (thesis Fig. 6.4).
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; name='stem'" scripts/figures/chladni_field.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   <name>.csv  x,y,ax,ay,magnitude
#       the cycle-averaged horizontal acceleration <a> = (ax, ay) [m/s^2] and its magnitude at
#       the cell centres (x, y) [m] of a uniform N x N grid over a rectangular region, row-major
#       with x fastest (N = sqrt(number of rows))
#
# and writes into the same folder:
#
#   <name>.png / <name>.svg
#       contour lines of the magnitude, coloured by level (colour box |<a>| [m/s^2]), and one
#       arrow per cell proportional to (ax, ay), centred on the cell centre, the longest being
#       0.9 grid spacings; x and y to the same scale, over the region covered by the cells.
#
# A missing file, one without data rows, or one whose row count is not the square of an N >= 2
# is reported on stderr and nothing is drawn.

if (!exists("dir")) dir = "."
if (!exists("name")) name = "field"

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
    sprintf("set terminal %s size 1000,800 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b

f_field = dir . "/" . name . ".csv"
nrows = ndata(f_field)
ngrid = int(floor(sqrt(nrows) + 0.5))
# why the figure cannot be drawn, or "" (gnuplot 5.4 has no else-if)
skip = (nrows == 0) ? "missing or without data rows" : \
       (ngrid < 2 || ngrid * ngrid != nrows) ? sprintf("has %d rows, not the square of a grid size >= 2", nrows) : ""
if (strlen(skip) > 0) {
    print sprintf("chladni_field.gp: %s %s, figure skipped", f_field, skip)
} else {
    # pre-pass: the points into arrays (to write them back as a grid below) and the ranges
    array X[nrows]; array Y[nrows]; array AX[nrows]; array AY[nrows]; array M[nrows]
    xmin = 1e300; xmax = -1e300; ymin = 1e300; ymax = -1e300; mmin = 1e300; mmax = 0; amax = 0; k = 0
    keep(x, y, ax, ay, m) = (k = k + 1, X[k] = x, Y[k] = y, AX[k] = ax, AY[k] = ay, M[k] = m, \
        xmin = min(xmin, x), xmax = max(xmax, x), ymin = min(ymin, y), ymax = max(ymax, y), \
        mmin = min(mmin, m), mmax = max(mmax, m), amax = max(amax, sqrt(ax**2 + ay**2)), 0)
    set table $SCAN separator comma
    plot f_field every ::1 using (keep($1, $2, $3, $4, $5)):(0) with table
    unset table

    # contouring needs grid data, i.e. one block per row of the grid, which the CSV (no blank
    # lines) is not; the grid is written out again as blocks, whitespace separated like the
    # contour table made from it (set table writes contours whitespace separated whatever its
    # separator option), so both can go into one plot command
    set print $GRID
    do for [k = 1 : nrows] {
        print sprintf("%.17g %.17g %.17g %.17g %.17g", X[k], Y[k], AX[k], AY[k], M[k])
        if (k % ngrid == 0) { print "" }
    }
    unset print
    set datafile separator whitespace

    # contour lines as 2D curves, the level in the third column (colours them below); a constant
    # magnitude has none
    has_contours = (mmax > mmin)
    if (has_contours) {
        set contour base
        unset surface
        set cntrparam linear levels auto 10
        set table $CONTOURS
        splot $GRID using 1:2:5 with lines
        unset table
        unset contour
    }

    hx = (xmax - xmin) / (ngrid - 1); hy = (ymax - ymin) / (ngrid - 1)
    # arrows: the longest is 0.9 of the smaller spacing; centred on the cell centre (the tail half
    # an arrow back from it) so that none reaches beyond its own cell
    ascale = (amax > 0) ? 0.9 * min(hx, hy) / amax : 0
    tail(x, a) = x - ascale * a / 2
    set style arrow 1 head filled size screen 0.012,25 lw 1.5 lc rgb "#202020"

    do for [ext in "png svg"] {
        eval set_out(name, ext)
        set title "cycle-averaged acceleration (eq. 6.6)"
        # equal scales, so that the arrows point where the field points
        set size ratio -1
        set xrange [xmin - hx / 2 : xmax + hx / 2]
        set yrange [ymin - hy / 2 : ymax + hy / 2]
        set xlabel "x [m]"
        set ylabel "y [m]"
        set format x "%g"; set format y "%g"
        set grid xtics ytics lc rgb "#e4e4e4" lw 1
        # dark colours only: the lines are drawn on white
        set palette defined (0 "#1a2a80", 1 "#2a7ab8", 2 "#2b9a6a", 3 "#d08a10", 4 "#b01a1a")
        set cbrange [0 : (mmax > 0 ? mmax : 1)]
        set cblabel "|<a>| [m/s^2]"
        set colorbox
        unset key
        if (has_contours) {
            plot $CONTOURS using 1:2:3 with lines lw 2 lc palette, \
                 $GRID using (tail($1, $3)):(tail($2, $4)):(ascale * $3):(ascale * $4) with vectors as 1
        } else {
            plot $GRID using (tail($1, $3)):(tail($2, $4)):(ascale * $3):(ascale * $4) with vectors as 1
        }
        unset output
    }
}
