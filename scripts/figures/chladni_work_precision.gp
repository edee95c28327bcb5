# chladni_work_precision.gp -- work-precision diagram of the Chladni trajectory predictions.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'" scripts/figures/chladni_work_precision.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   work_precision.csv  method,integrator,rtol,max_position_error_m,wall_time_s,steps,rhs_evaluations
#       one row per (method, integrator, tolerance); method is averaged or full (the averaged or
#       the full equations of motion), integrator a name without spaces or commas (gsl-rk8pd,
#       cvode-adams, ...); max_position_error_m is the largest position error against a reference
#
# and writes into the same folder:
#
#   chladni_work_precision.png / chladni_work_precision.svg
#       two panels side by side, method averaged (left) and full (right): log-log largest
#       position error (y) against wall time (x), on the same ranges in both panels; one line
#       with points per integrator, in order of first appearance, with a key.
#
# Rows with a non-positive error or time cannot go on a log axis and are left out. A missing file
# or one without data rows is reported on stderr and nothing is drawn; a method without usable
# rows gets an empty panel saying so.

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
    sprintf("set terminal %s size 1200,750 enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 15 : 16), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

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
methods = "averaged full"
if (ndata(f_wp) == 0) {
    print sprintf("chladni_work_precision.gp: %s missing or without data rows, figure skipped", f_wp)
} else {
    # pre-pass: integrator names in order of first appearance (one colour each in both panels),
    # the methods and the method/integrator pairs with a usable row, and the ranges of the usable
    # values (columns: 1 method, 2 integrator, 4 error, 5 wall time)
    names = " "; usable = " "
    inlist(l, s) = strstrt(l, " " . s . " ") > 0
    addto(l, s) = inlist(l, s) ? l : l . s . " "
    emin = 1e300; emax = -1e300; tmin = 1e300; tmax = -1e300
    scan(m, s, e, t) = (names = addto(names, s), (e > 0 && t > 0) ? \
        (emin = min(emin, e), emax = max(emax, e), tmin = min(tmin, t), tmax = max(tmax, t), \
         usable = addto(addto(usable, m), m . "/" . s)) : 0, 0)
    set table $SCAN separator comma
    plot f_wp every ::1 using (scan(strcol(1), strcol(2), $4, $5)):(0) with table
    unset table
    nint = words(names)

    if (emax <= 0) {
        print "chladni_work_precision.gp: work_precision.csv has no row with positive error and wall time, figure skipped"
    } else {
        # colours and point types per integrator (cycled when there are more than eight)
        cols = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #17becf #8c564b #000000"
        pts = "7 5 9 11 13 15 4 6"
        colof(i) = word(cols, 1 + (i - 1) % 8)
        ptof(i) = int(word(pts, 1 + (i - 1) % 8))
        # y value of a row for method m and integrator i: its error where error and time are positive
        yof(m, i) = (strcol(1) eq m && strcol(2) eq word(names, i) && $4 > 0 && $5 > 0) ? $4 : NaN
        # key entry of integrator i in the panel of method m; one without usable rows there keeps
        # its entry (same key in both panels), saying why nothing is drawn
        keyof(m, i) = word(names, i) . (inlist(usable, m . "/" . word(names, i)) ? "" : " (none > 0)")

        do for [ext in "png svg"] {
            eval set_out("chladni_work_precision", ext)
            set multiplot layout 1,2 title "trajectory predictions: position error against run time"
            set logscale xy
            set grid xtics ytics lc rgb "#dddddd" lw 1
            # below each panel: the curves may reach any corner, and an opaque key would hide them
            set key bmargin center horizontal samplen 2 width 2 height 1 noenhanced
            set xlabel "wall time [s]"
            set ylabel "max position error [m]"

            # both panels on the same ranges, so that the methods compare at a glance
            ta = loglo(tmin, tmax, 1.5); tb = loghi(tmin, tmax, 1.5)
            tdec = 1.0; tfine = 0.3
            eval(logtic_cmd)
            eval("set xtics " . tl)
            set format x tf
            set xrange [ta:tb]

            ta = loglo(emin, emax, 2.0); tb = loghi(emin, emax, 2.0)
            tdec = 2.5; tfine = 1.0
            eval(logtic_cmd)
            eval("set ytics " . tl)
            set format y tf
            set yrange [ta:tb]

            do for [m in methods] {
                set title sprintf("%s equations", m)
                if (inlist(usable, m)) {
                    plot for [i = 1 : nint] f_wp every ::1 using 5:(yof(m, i)) with linespoints lw 2 \
                             pt ptof(i) ps 1.2 lc rgb colof(i) title keyof(m, i)
                } else {
                    set label 1 sprintf("no rows of method %s\nwith positive error and time", m) \
                        at graph 0.5, graph 0.5 center noenhanced
                    plot 1e300 notitle
                    unset label 1
                }
            }
            unset multiplot
            unset output
        }
    }
}
