# coarsen2d_work_precision.gp -- work-precision diagrams of the 2D cone model: the cell integrals
# and the merge times.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'" scripts/figures/coarsen2d_work_precision.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   cells_work_precision.csv  quadrature_points,quadrature_tolerance,max_relative_error,seconds_per_call
#       one row per (Gauss-Legendre points per arc piece, partition tolerance); max_relative_error
#       is the largest relative error of the cell integrals against a reference
#   merge_work_precision.csv  heights,quadrature_points,rtol,max_relative_error,wall_time_s,steps,
#                             rhs_evaluations,matching_merges
#       one row per (height method, quadrature points, tolerance); heights is a name without
#       spaces or commas (index-reduced, newton); max_relative_error is that of the merge times
#
# and writes into the same folder:
#
#   coarsen2d_work_precision.png / coarsen2d_work_precision.svg
#       two panels side by side: log-log max relative error (y) of the cell integrals against the
#       seconds per call (left; one line per partition tolerance, each point labelled with its
#       number of quadrature points) and of the merge times against the wall time (right; one line
#       per height method and quadrature points); lines in order of first appearance, with a key.
#
# Rows with a non-positive error or time cannot go on a log axis and are left out. A missing file,
# one without data rows or one without usable rows gets a panel saying so; when neither file has
# usable rows this is reported on stderr and nothing is drawn.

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
    sprintf("set terminal %s size 1300,760 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
loglo(a, b, p) = (a < b) ? a / p : a / 3.0
loghi(a, b, p) = (a < b) ? b * p : b * 3.0
inlist(l, s) = strstrt(l, " " . s . " ") > 0
addto(l, s) = inlist(l, s) ? l : l . s . " "

# tics for a log axis over [ta, tb]: sets tl (tic list, used as eval("set xtics " . tl)) and tf
# (format); decades only for a span of more than tdec decades, else mantissas 1 2 5, or 1..9
# for a span below tfine decades
logtic_cmd = 'tspan = log10(tb / ta); if (tspan > tdec) { tl = "autofreq"; tf = "10^{%T}" } else { tmant = (tspan > tfine) ? "1 2 5" : "1 2 3 4 5 6 7 8 9"; tl = ""; do for [tk = floor(log10(ta)) - 1 : ceil(log10(tb)) + 1] { do for [tm in tmant] { tl = tl . sprintf("%s%.12g", (strlen(tl) ? "," : "("), (tm + 0) * 10.0**tk) } }; tl = tl . ")"; tf = "%h" }'
# log axes of one panel from the ranges [xa:xb] (time) and [ya:yb] (error) of its usable rows
axes_cmd = 'ta = loglo(xa, xb, 1.5); tb = loghi(xa, xb, 1.5); tdec = 1.6; tfine = 0.3; eval(logtic_cmd); eval("set xtics " . tl); set format x tf; set xrange [ta:tb]; ta = loglo(ya, yb, 2.0); tb = loghi(ya, yb, 2.0); tdec = 2.5; tfine = 1.0; eval(logtic_cmd); eval("set ytics " . tl); set format y tf; set yrange [ta:tb]'
# a panel without data: the reason in its middle
empty_cmd = 'set key off; set label 1 why at graph 0.5, graph 0.5 center noenhanced; set xrange [0.1:10]; set yrange [0.1:10]; set xtics autofreq; set ytics autofreq; set format x "%g"; set format y "%g"; plot 1e300 notitle; unset label 1; set key on'

# colours and point types per line (cycled when there are more than eight)
cols = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #17becf #8c564b #000000"
pts = "7 5 9 11 13 15 4 6"
colof(i) = word(cols, 1 + (i - 1) % 8)
ptof(i) = int(word(pts, 1 + (i - 1) % 8))

# pre-pass over the cell integrals (columns: 1 points, 2 tolerance, 3 error, 4 seconds per call):
# the tolerances in order of first appearance and the ranges of the usable rows
f_c = dir . "/cells_work_precision.csv"
tols = " "; nc = 0
cxa = 1e300; cxb = -1e300; cya = 1e300; cyb = -1e300
scan_c(tol, e, t) = (tols = addto(tols, tol), (e > 0 && t > 0) ? (nc = nc + 1, \
    cya = min(cya, e), cyb = max(cyb, e), cxa = min(cxa, t), cxb = max(cxb, t)) : 0, 0)
if (ndata(f_c) > 0) {
    set table $SCAN separator comma
    plot f_c every ::1 using (scan_c(sprintf("%.6g", $2), $3, $4)):(0) with table
    unset table
}
ntol = words(tols)
why_c = ndata(f_c) == 0 ? "cells_work_precision.csv\nmissing or without data rows" : \
    "no cell integral rows\nwith positive error and time"

# pre-pass over the merge times (columns: 1 heights, 2 points, 4 error, 5 wall time): the
# height method / quadrature points pairs in order of first appearance and the ranges
f_m = dir . "/merge_work_precision.csv"
pairs = " "; nm = 0
mxa = 1e300; mxb = -1e300; mya = 1e300; myb = -1e300
scan_m(p, e, t) = (pairs = addto(pairs, p), (e > 0 && t > 0) ? (nm = nm + 1, \
    mya = min(mya, e), myb = max(myb, e), mxa = min(mxa, t), mxb = max(mxb, t)) : 0, 0)
if (ndata(f_m) > 0) {
    set table $SCAN separator comma
    plot f_m every ::1 using (scan_m(strcol(1) . "/" . sprintf("%d", $2), $4, $5)):(0) with table
    unset table
}
npair = words(pairs)
why_m = ndata(f_m) == 0 ? "merge_work_precision.csv\nmissing or without data rows" : \
    "no merge time rows\nwith positive error and time"
pair_heights(i) = (pp = word(pairs, i), pp[1:strstrt(pp, "/") - 1])
pair_points(i) = (pp = word(pairs, i), int(pp[strstrt(pp, "/") + 1:]))

# y value of a row of line i where error e and time t are positive, else NaN
ok(e, t) = e > 0 && t > 0
yc(i) = (sprintf("%.6g", $2) eq word(tols, i) && ok($3, $4)) ? $3 : NaN
ym(i) = (strcol(1) eq pair_heights(i) && int($2) == pair_points(i) && ok($4, $5)) ? $4 : NaN

if (nc == 0 && nm == 0) {
    print sprintf("coarsen2d_work_precision.gp: no usable rows in %s or %s, figure skipped", f_c, f_m)
} else {
    do for [ext in "png svg"] {
        eval set_out("coarsen2d_work_precision", ext)
        set multiplot layout 1,2 title "2D cone model: work-precision"
        set logscale xy
        set grid xtics ytics lc rgb "#dddddd" lw 1
        # keys below the panels (curves may reach any corner), in two columns; one bottom margin
        # for both panels, sized for the longer key, so that the panels line up
        set key bmargin center horizontal maxcols 2 samplen 1.5 width 0 font ",12" noenhanced
        set bmargin 4.5 + 1.0 * ceil(max(nc > 0 ? ntol : 0, nm > 0 ? npair : 0) / 2.0)
        set ylabel "max relative error"

        # left: cell integrals, one line per partition tolerance, points labelled by point count
        set title "cell integrals"
        set xlabel "seconds per call"
        if (nc > 0) {
            xa = cxa; xb = cxb; ya = cya; yb = cyb
            eval(axes_cmd)
            plot for [i = 1 : ntol] f_c every ::1 using 4:(yc(i)) with linespoints lw 2 \
                     pt ptof(i) ps 1.2 lc rgb colof(i) title "tol " . word(tols, i), \
                 for [i = 1 : ntol] f_c every ::1 using 4:(yc(i)):(sprintf("%d", $1)) with labels \
                     left offset char 0.5, char 0.5 font ",10" tc rgb colof(i) notitle
        } else {
            why = why_c
            eval(empty_cmd)
        }

        # right: merge times, one line per height method and quadrature points
        set title "merge times"
        set xlabel "wall time [s]"
        if (nm > 0) {
            xa = mxa; xb = mxb; ya = mya; yb = myb
            eval(axes_cmd)
            plot for [i = 1 : npair] f_m every ::1 using 5:(ym(i)) with linespoints lw 2 \
                     pt ptof(i) ps 1.2 lc rgb colof(i) \
                     title sprintf("%s, %d pts", pair_heights(i), pair_points(i))
        } else {
            why = why_m
            eval(empty_cmd)
        }
        unset multiplot
        unset output
    }
}
