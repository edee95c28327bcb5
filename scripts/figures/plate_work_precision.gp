# plate_work_precision.gp -- work-precision diagram of the plate deflection series.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'" scripts/figures/plate_work_precision.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#
#   work_precision.csv  case,tol,w,error_estimate,true_error,terms,time_per_evaluation_s
#       one row per (case, tolerance); case is a name without spaces or commas (plate-centre,
#       membrane-offcentre, ...); error_estimate is the rigorous bound on the truncation error
#       of the deflection w, true_error its distance from a reference evaluation
#
# and writes into the same folder:
#
#   plate_work_precision.png / plate_work_precision.svg
#       log-log error (y) against time per evaluation (x); one colour per case, in order of
#       first appearance: solid line with points for the true error, dashed line for the bound;
#       with a key.
#
# Rows with a non-positive value cannot go on a log axis and are left out of the curve concerned
# (the true error is exactly 0 where the series has converged to the reference). A missing file
# or one without data rows is reported on stderr and nothing is drawn.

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
    sprintf("set terminal %s size 1100,900 enhanced font '%s,%d' %s; set output out_path", \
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
if (ndata(f_wp) == 0) {
    print sprintf("plate_work_precision.gp: %s missing or without data rows, figure skipped", f_wp)
} else {
    # pre-pass: case names in order of first appearance, the cases with a usable bound (okb) and
    # true error (okt), and the ranges of the values that can go on the log axes (columns: 1 case,
    # 4 bound, 5 true error, 7 time per evaluation)
    names = " "; okb = " "; okt = " "
    inlist(l, s) = strstrt(l, " " . s . " ") > 0
    addto(l, s) = inlist(l, s) ? l : l . s . " "
    emin = 1e300; emax = -1e300; tmin = 1e300; tmax = -1e300
    usable(e, t) = (e > 0 && t > 0) ? (emin = min(emin, e), emax = max(emax, e), \
                                       tmin = min(tmin, t), tmax = max(tmax, t), 1) : 0
    scan(s, b, e, t) = (names = addto(names, s), \
                        usable(b, t) ? (okb = addto(okb, s)) : 0, usable(e, t) ? (okt = addto(okt, s)) : 0, 0)
    set table $SCAN separator comma
    plot f_wp every ::1 using (scan(strcol(1), $4, $5, $7)):(0) with table
    unset table
    ncase = words(names)

    if (emax <= 0) {
        print "plate_work_precision.gp: work_precision.csv has no row with positive error and time, figure skipped"
    } else {
        # colours and point types per case (cycled when there are more than eight)
        cols = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #17becf #8c564b #000000"
        pts = "7 5 9 11 13 15 4 6"
        colof(i) = word(cols, 1 + (i - 1) % 8)
        ptof(i) = int(word(pts, 1 + (i - 1) % 8))
        # y value of a row for case i: the error e where it and the time are positive
        yof(i, e) = (strcol(1) eq word(names, i) && e > 0 && $7 > 0) ? e : NaN
        # key entry of case i, kind "true" or "bound"; a curve without usable rows keeps its
        # entry (and the key its layout), saying why nothing is drawn
        keyof(i, kind, ok) = word(names, i) . " " . kind . (inlist(ok, word(names, i)) ? "" : " (none > 0)")

        do for [ext in "png svg"] {
            eval set_out("plate_work_precision", ext)
            set title "deflection series: error against run time"
            set logscale xy
            set grid xtics ytics lc rgb "#dddddd" lw 1
            # below the plot (the curves reach into every corner); the true errors fill the first
            # column of the key, the bounds the second, so that a row holds one case
            set key bmargin center vertical maxrows ncase spacing 1.1 samplen 3 height 1 noenhanced
            set xlabel "time per evaluation [s]"
            set ylabel "absolute error of the deflection w"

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

            plot for [i = 1 : ncase] f_wp every ::1 using 7:(yof(i, $5)) with linespoints lw 2 \
                     pt ptof(i) ps 1.1 lc rgb colof(i) title keyof(i, "true", okt), \
                 for [i = 1 : ncase] f_wp every ::1 using 7:(yof(i, $4)) with lines lw 2 dt 2 \
                     lc rgb colof(i) title keyof(i, "bound", okb)
            unset output
        }
    }
}
