# dem_plate_positions.gp -- top view of the beads on a resonating plate at the end of a DEM run,
# with the nodal lines and the anti-nodes of the mode (the Chladni pattern).
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; Lx='0.62'; Ly='0.62'; k='2'; l='2'; title_text='...'" \
#             scripts/figures/dem_plate_positions.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   plate_positions.csv  x,y
#       one row per bead: its final position [m] on the plate [0,Lx] x [0,Ly]
#
# Optional variables (numbers, or strings holding them, as nvs passes them):
#   Lx, Ly       the plate's sides [m] (0.62 each unless given)
#   k, l         the mode numbers (2 each unless given): the nodal lines are x = i Lx/k and
#                y = j Ly/l, the anti-nodes ((i + 1/2) Lx/k, (j + 1/2) Ly/l), i, j integers, the
#                points inside the plate
#   title_text   the title (a string, drawn as it is, without enhanced-text markup); absent or
#                empty: "bead positions on the plate (N beads)"
#
# and writes into the same folder:
#
#   plate_positions.png / plate_positions.svg
#       the plate [0,Lx] x [0,Ly] seen from above, x and y to the same scale (a square for a square
#       plate): its outline as a thin black frame, the nodal lines inside it as thin dashed grey
#       lines (those on the edges, x = 0, Lx and y = 0, Ly, fall on the frame), the anti-nodes as
#       small grey plus signs, and the beads as small dark dots on top; the key below the plot.
#
# The canvas is 900 pixels wide and, for a square plate, 950 high; a plate of another aspect ratio
# gets a height to fit it (450 to 1800). The view shows the plate with a margin of 3 % around it;
# beads beyond the margin are left out and their number reported on stderr. A missing file or one
# without data rows is reported on stderr and nothing is drawn; a mode number or side that is not
# positive is reported and the default used.

if (!exists("dir")) dir = "."
if (!exists("Lx")) Lx = 0.62
if (!exists("Ly")) Ly = 0.62
if (!exists("k")) k = 2
if (!exists("l")) l = 2
if (!exists("title_text")) title_text = ""
Lx = Lx + 0.0  # nvs passes them as strings
Ly = Ly + 0.0
k = k + 0.0
l = l + 0.0
if (!(Lx > 0)) { print sprintf("dem_plate_positions.gp: Lx = %g is not positive, 0.62 used", Lx); Lx = 0.62 }
if (!(Ly > 0)) { print sprintf("dem_plate_positions.gp: Ly = %g is not positive, 0.62 used", Ly); Ly = 0.62 }
if (!(k > 0)) { print sprintf("dem_plate_positions.gp: k = %g is not positive, 2 used", k); k = 2.0 }
if (!(l > 0)) { print sprintf("dem_plate_positions.gp: l = %g is not positive, 2 used", l); l = 2.0 }

set datafile separator ','
set encoding utf8

# a string quoted for the shell, so that file names with a ' in them still work in system()
shq(s) = "'" . shq_body(s) . "'"
shq_body(s) = (shq_at = strstrt(s, "'")) == 0 ? s : s[1:shq_at - 1] . "'\\''" . shq_body(s[shq_at + 1:])
ndata(f) = int(system(sprintf("tail -n +2 %s 2>/dev/null | grep -c '[^[:space:]]'", shq(f))))

fontname = "DejaVu Sans"
# the output path goes through the variable out_path rather than into the command text, so that
# quotes in dir cannot break the command
# the canvas is 900 wide and as high as the plate's aspect asks (950 for a square plate)
set_out(name, ext) = (out_path = sprintf("%s/%s.%s", dir, name, ext), \
    sprintf("set terminal %s size 900,%d enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), canvas_h, fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
canvas_h = int(min(max(210 + 740 * Ly / Lx, 450), 1800))

f_pos = dir . "/plate_positions.csv"
nrows = ndata(f_pos)
if (nrows == 0) {
    print sprintf("dem_plate_positions.gp: %s missing or without data rows, figure skipped", f_pos)
} else {
    pad = 0.03 * max(Lx, Ly)

    # beads outside the view (or without a finite position)
    nout = 0
    count_out(x, y) = (x >= -pad && x <= Lx + pad && y >= -pad && y <= Ly + pad) ? 0 : (nout = nout + 1, 0)
    set table $SCAN separator comma
    plot f_pos every ::1 using (count_out($1, $2)):(0) with table
    unset table
    if (nout > 0) {
        print sprintf("dem_plate_positions.gp: %d of the %d beads in %s lie outside the view of the plate, left out", \
                      nout, nrows, f_pos)
    }

    # the nodal lines inside the plate, one block (two points) each: x = i Lx/k for 0 < i < k,
    # y = j Ly/l for 0 < j < l (the edges are drawn as the plate's outline)
    nnodal = 0
    set print $NODAL
    do for [i = 1 : int(ceil(k)) - 1] {
        if (i / k < 1) {
            print sprintf("%.17g,0", i * Lx / k); print sprintf("%.17g,%.17g", i * Lx / k, Ly); print ""
            nnodal = nnodal + 1
        }
    }
    do for [j = 1 : int(ceil(l)) - 1] {
        if (j / l < 1) {
            print sprintf("0,%.17g", j * Ly / l); print sprintf("%.17g,%.17g", Lx, j * Ly / l); print ""
            nnodal = nnodal + 1
        }
    }
    unset print
    # the anti-nodes: ((i + 1/2) Lx/k, (j + 1/2) Ly/l) inside the plate
    set print $ANTINODES
    do for [i = 0 : int(ceil(k + 0.5))] {
        do for [j = 0 : int(ceil(l + 0.5))] {
            if ((i + 0.5) / k < 1 && (j + 0.5) / l < 1) {
                print sprintf("%.17g,%.17g", (i + 0.5) * Lx / k, (j + 0.5) * Ly / l)
            }
        }
    }
    unset print
    # the plate's outline
    set print $PLATE
    print "0,0"; print sprintf("%.17g,0", Lx); print sprintf("%.17g,%.17g", Lx, Ly)
    print sprintf("0,%.17g", Ly); print "0,0"
    unset print

    set style line 1 lw 1.2 lc rgb "#000000"
    set style line 2 lw 1 dt 2 lc rgb "#909090"
    set style line 3 pt 1 ps 1.2 lw 1.5 lc rgb "#909090"
    set style line 4 pt 7 ps 0.4 lc rgb "#1a1a2e"

    do for [ext in "png svg"] {
        eval set_out("plate_positions", ext)
        if (strlen(title_text) > 0) {
            set title title_text noenhanced
        } else {
            set title sprintf("bead positions on the plate (%d bead%s)", nrows, nrows == 1 ? "" : "s")
        }
        # equal scales: the plate as it is
        set size ratio -1
        set xrange [-pad : Lx + pad]
        set yrange [-pad : Ly + pad]
        set xlabel "x [m]"
        set ylabel "y [m]"
        set format x "%g"; set format y "%g"
        set key bmargin center horizontal maxrows 1 samplen 2 width 0
        set bmargin 6
        # plate, nodal lines and anti-nodes first, the beads on top
        cmd = "plot $PLATE using 1:2 with lines ls 1 title 'plate'"
        if (nnodal > 0) { cmd = cmd . ", $NODAL using 1:2 with lines ls 2 title 'nodal lines'" }
        if (|$ANTINODES| > 0) { cmd = cmd . ", $ANTINODES using 1:2 with points ls 3 title 'anti-nodes'" }
        cmd = cmd . ", f_pos every ::1 using 1:2 with points ls 4 title 'beads'"
        eval(cmd)
        unset output
    }
}
