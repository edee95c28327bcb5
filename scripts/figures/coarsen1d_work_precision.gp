# coarsen1d_work_precision.gp -- work-precision diagram of the 1D coarsening integrators.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'" scripts/figures/coarsen1d_work_precision.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   work_precision.csv  integrator,rtol,max_rel_error,wall_time_s,rhs_evals,steps
#       one row per (integrator, tolerance); integrator is a name without spaces or commas
#       (cvode-bdf, cvode-adams, arkode-erk, gsl-rk8pd, ...); max_rel_error is the largest
#       relative error of the merge times against a reference run
#
# and writes into the same folder:
#
#   work_precision.png / work_precision.svg
#       two panels side by side: max relative error of the merge times (log y) against wall
#       time (log x, left) and against the number of right-hand-side evaluations (log x,
#       right); one line with points per integrator, in file order, with a key.
#
# Rows with a non-positive error, time or evaluation count cannot go on a log axis and are
# left out of the panel concerned. A missing file or one without data rows is reported on
# stderr and nothing is drawn.

if (!exists("dir")) dir = "."

set datafile separator ','
set encoding utf8

ndata(f) = int(system(sprintf("tail -n +2 '%s' 2>/dev/null | grep -c '[^[:space:]]'", f)))

fontname = "DejaVu Sans"
set_out(name, ext) = sprintf("set terminal %s size 1000,750 enhanced font '%s,%d' %s; set output '%s/%s.%s'", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'"), dir, name, ext)

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
loglo(a, b, p) = (a < b) ? a / p : a / 3.0
loghi(a, b, p) = (a < b) ? b * p : b * 3.0

# tics for a log axis over [ta, tb]: sets tl (tic list, used as eval("set xtics " . tl)) and tf
# (format); decades only for a span of more than tdec decades, else mantissas 1 2 5, or 1..9
# for a span below tfine decades
tdec = 2.5; tfine = 1.0
logtic_cmd = 'tspan = log10(tb / ta); if (tspan > tdec) { tl = "autofreq"; tf = "10^{%T}" } else { tmant = (tspan > tfine) ? "1 2 5" : "1 2 3 4 5 6 7 8 9"; tl = ""; do for [tk = floor(log10(ta)) - 1 : ceil(log10(tb)) + 1] { do for [tm in tmant] { tl = tl . sprintf("%s%.12g", (strlen(tl) ? "," : "("), (tm + 0) * 10.0**tk) } }; tl = tl . ")"; tf = "%h" }'

f_wp = dir . "/work_precision.csv"
if (ndata(f_wp) == 0) {
    print sprintf("coarsen1d_work_precision.gp: %s missing or without data rows, figure skipped", f_wp)
} else {
    # pre-pass: integrator names in order of first appearance, and the ranges of the positive
    # values (columns: 1 error, 2 wall time, 3 rhs evals, 4 row is usable in panel 1, 5 in panel 2)
    names = " "; ok1 = " "; ok2 = " "
    addname(s) = (strstrt(names, " " . s . " ") == 0 ? (names = names . s . " ") : 0, \
                  ($3 > 0 && $4 > 0 && strstrt(ok1, " " . s . " ") == 0) ? (ok1 = ok1 . s . " ") : 0, \
                  ($3 > 0 && $5 > 0 && strstrt(ok2, " " . s . " ") == 0) ? (ok2 = ok2 . s . " ") : 0, 0)
    inlist(l, s) = strstrt(l, " " . s . " ") > 0
    emin = 1e300; emax = -1e300; wmin = 1e300; wmax = -1e300; rmin = 1e300; rmax = -1e300
    upd(e, w, r) = (e > 0 ? (emin = min(emin, e), emax = max(emax, e)) : 0, \
                    (e > 0 && w > 0) ? (wmin = min(wmin, w), wmax = max(wmax, w)) : 0, \
                    (e > 0 && r > 0) ? (rmin = min(rmin, r), rmax = max(rmax, r)) : 0, 0)
    set table $SCAN separator comma
    plot f_wp every ::1 using (addname(strcol(1)) + upd($3, $4, $5)):(0) with table
    unset table
    nint = words(names)

    if (nint == 0 || emax <= 0 || (wmax <= 0 && rmax <= 0)) {
        print "coarsen1d_work_precision.gp: work_precision.csv has no row with positive error and cost, figure skipped"
    } else {
        # colours and point types per integrator (cycled when there are more than eight)
        cols = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #17becf #8c564b #000000"
        pts = "7 5 9 11 13 15 4 6"
        colof(i) = word(cols, 1 + (i - 1) % 8)
        ptof(i) = int(word(pts, 1 + (i - 1) % 8))
        # y value of a row for integrator i: its error where error and cost c are positive
        yof(i, e, c) = (strcol(1) eq word(names, i) && e > 0 && c > 0) ? e : NaN
        # plot command for one panel (xcol: 4 wall time, 5 rhs evals), over the integrators
        # with at least one usable row (list ok), keeping each integrator's colour and symbol
        panel(xcol, ok) = "plot " . panel_terms(xcol, ok, 1)
        panel_terms(xcol, ok, i) = (i > nint) ? "" : \
            (inlist(ok, word(names, i)) ? \
             sprintf("f_wp every ::1 using %d:(yof(%d, $3, $%d)) with linespoints lw 2 pt %d ps 1.2 lc rgb '%s' title '%s' noenhanced, ", \
                     xcol, i, xcol, ptof(i), colof(i), word(names, i)) : "") . panel_terms(xcol, ok, i + 1)

        ea = loglo(emin, emax, 2.0); eb = loghi(emin, emax, 2.0)

        do for [ext in "png svg"] {
            eval set_out("work_precision", ext)
            set multiplot layout 1,2 title "work-precision of the merge times (1D coarsening)"
            set logscale xy
            set grid xtics ytics lc rgb "#dddddd" lw 1
            set key top right box opaque spacing 1.1 samplen 2
            set bars small
            set ylabel "max relative error of merge times"
            ta = ea; tb = eb
            eval(logtic_cmd)
            eval("set ytics " . tl)
            set format y tf
            set yrange [ea:eb]

            # left: error against wall time
            set xlabel "wall time [s]"
            if (wmax > 0) {
                ta = loglo(wmin, wmax, 1.5); tb = loghi(wmin, wmax, 1.5)
                tdec = 1.0; tfine = 0.3
                eval(logtic_cmd)
                tdec = 2.5; tfine = 1.0
                eval("set xtics " . tl)
                set format x tf
                set xrange [ta:tb]
                cmd = panel(4, ok1)
                eval(cmd[1:strlen(cmd) - 2])
            } else {
                set label 1 "no positive wall times" at graph 0.5, graph 0.5 center
                set xrange [0.1:10]
                set format x "%g"
                set xtics autofreq
                plot 1e300 notitle
                unset label 1
            }

            # right: error against rhs evaluations
            set xlabel "right-hand-side evaluations"
            if (rmax > 0) {
                ta = loglo(rmin, rmax, 1.5); tb = loghi(rmin, rmax, 1.5)
                tdec = 1.0; tfine = 0.3
                eval(logtic_cmd)
                tdec = 2.5; tfine = 1.0
                eval("set xtics " . tl)
                set format x tf
                set xrange [ta:tb]
                cmd = panel(5, ok2)
                eval(cmd[1:strlen(cmd) - 2])
            } else {
                set label 1 "no positive rhs evaluation counts" at graph 0.5, graph 0.5 center
                set xrange [0.1:10]
                set format x "%g"
                set xtics autofreq
                plot 1e300 notitle
                unset label 1
            }
            unset multiplot
            unset output
        }
    }
}
