# dem_plate_pattern.gp -- how a Chladni pattern forms in a DEM run on a resonating plate: the
# fractions of the beads near the nodal lines and near the anti-nodes against time.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; uniform_nodal='0.26'; uniform_antinodal='0.13'; title_text='...'" \
#             scripts/figures/dem_plate_pattern.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   plate_pattern.csv  time,near_nodal_lines,near_antinodes
#       one row per sampled time [s]: the fractions (in [0,1]) of the beads where the mode shape
#       phi = sin(k pi x / Lx) sin(l pi y / Ly) has |phi| < 0.2 (near the nodal lines) and
#       |phi| > 0.8 (near the anti-nodes)
#
# Optional variables (numbers, or strings holding them, as nvs passes them):
#   uniform_nodal, uniform_antinodal   the same fractions for beads spread uniformly over the
#                                      plate (the area fractions), drawn as dashed reference lines
#   title_text                         the title (a string, drawn as it is, without enhanced-text
#                                      markup); absent or empty: "beads near the nodal
#                                      lines and near the anti-nodes"
#
# and writes into the same folder:
#
#   plate_pattern.png / plate_pattern.svg
#       both fractions against time as lines with points on about 40 of the rows (blue: near the
#       nodal lines, "near nodal lines (|φ| < 0.2)"; red: "near anti-nodes (|φ| > 0.8)") and, where
#       given, each uniform value as a horizontal dashed line in the colour of its curve, labelled
#       "uniform"; y from 0 to 1, x over the times of the rows; the key below the plot (a row for
#       each curve, with its reference line beside it).
#
# A missing file or one without data rows is reported on stderr and nothing is drawn. Rows whose
# time or fraction is not a number leave a gap in the curve concerned.

if (!exists("dir")) dir = "."
have_un = exists("uniform_nodal")
have_ua = exists("uniform_antinodal")
if (have_un) { uniform_nodal = uniform_nodal + 0.0 }  # nvs passes it as a string
if (have_ua) { uniform_antinodal = uniform_antinodal + 0.0 }
if (!exists("title_text")) title_text = ""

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
    sprintf("set terminal %s size 1000,750 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
fin(v) = (v == v && abs(v) < 1e300)

f_pat = dir . "/plate_pattern.csv"
if (ndata(f_pat) == 0) {
    print sprintf("dem_plate_pattern.gp: %s missing or without data rows, figure skipped", f_pat)
} else {
    # pre-pass: the range of the times (rows with a usable time and at least one fraction)
    tmin = 1e300; tmax = -1e300; nok = 0
    scan(t, a, b) = (fin(t) && (fin(a) || fin(b))) ? (tmin = min(tmin, t), tmax = max(tmax, t), \
                                                      nok = nok + 1, 0) : 0
    set table $SCAN separator comma
    plot f_pat every ::1 using (scan($1, $2, $3)):(0) with table
    unset table

    if (nok == 0) {
        print sprintf("dem_plate_pattern.gp: %s has no row with a time and a fraction, figure skipped", f_pat)
    } else {
        # a single time gets a range of 1 s around it (from 0 for a time in [0, 0.5))
        if (tmax <= tmin) { tmin = (tmin >= 0) ? max(0, tmin - 0.5) : tmin - 0.5; tmax = tmin + 1 }
        # points on at most about 40 of the rows
        ppi = max(1, int(nok / 40))

        set style line 1 lw 2 pt 7 ps 0.6 lc rgb "#1f4fb4"
        set style line 2 lw 2 pt 5 ps 0.6 lc rgb "#d62728"
        set style line 3 lw 1.5 dt 2 lc rgb "#6f8fd0"
        set style line 4 lw 1.5 dt 2 lc rgb "#e8888a"

        # the reference lines, functions of x so that they span the whole time range
        ref_n(x) = uniform_nodal
        ref_a(x) = uniform_antinodal

        do for [ext in "png svg"] {
            eval set_out("plate_pattern", ext)
            if (strlen(title_text) > 0) {
                set title title_text noenhanced
            } else {
                set title "beads near the nodal lines and near the anti-nodes"
            }
            set xlabel "t [s]"
            set ylabel "fraction of the beads"
            set xrange [tmin : tmax]
            set yrange [0 : 1]
            set ytics 0.1
            set format x "%g"; set format y "%g"
            set grid xtics ytics lc rgb "#dddddd" lw 1
            # below the plot: the curves may run anywhere in [0,1]; the curves fill the first
            # column, their reference lines the second
            set key bmargin center vertical maxrows 2 spacing 1.2 samplen 3 width 1 reverse Left
            set bmargin 6
            set samples 2
            cmd = "plot f_pat every ::1 using 1:2 with linespoints ls 1 pi ppi " \
                  . "title 'near nodal lines (|φ| < 0.2)', " \
                  . "f_pat every ::1 using 1:3 with linespoints ls 2 pi ppi " \
                  . "title 'near anti-nodes (|φ| > 0.8)'"
            if (have_un) { cmd = cmd . ", ref_n(x) with lines ls 3 title 'uniform'" }
            # an empty key entry holds the place of an absent nodal line, so that the anti-nodal
            # reference stays beside its curve
            if (!have_un && have_ua) { cmd = cmd . ", keyentry with lines lt nodraw title ' '" }
            if (have_ua) { cmd = cmd . ", ref_a(x) with lines ls 4 title 'uniform'" }
            eval(cmd)
            unset output
        }
    }
}
