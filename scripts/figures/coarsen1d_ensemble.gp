# coarsen1d_ensemble.gp -- figures of a 1D coarsening ensemble (thesis Fig. 4.8, 4.9, 4.14, 4.15).
#
# Usage:  gnuplot -e "dir='/abs/path/to/ensemble'" scripts/figures/coarsen1d_ensemble.gp
#
# Reads CSV files (comma separated, one header line) from the folder `dir` and writes
# PNG (pngcairo, 1000x750) and SVG files into the same folder:
#
#   tau_N.csv      N,mean_tau,stderr,count   mean lifetime of the N-heap state per N
#   tau_N_fit.csv  N,tau_fit                 fitted power law, rows only over the fit range
#       -> tau_N.png / tau_N.svg             log-log tau_N vs N with standard-error bars and the
#                                            fitted power law as a line (Fig. 4.8 / 4.14);
#                                            rows with count 0 or mean_tau <= 0 are skipped;
#                                            a bar whose lower end would be <= 0 is drawn
#                                            upwards only (log axis)
#   N_of_t.csv     t,mean_N                  ensemble-mean number of heaps vs time
#       -> N_of_t.png / N_of_t.svg           log-log, with a dashed reference slope t^(-1/2)
#                                            anchored at the last data point (Fig. 4.8 inset)
#   lifetime_distribution.csv  N,bin_lo,bin_hi,density
#                                            density of tau_N/<tau_N> per N (long format)
#       -> lifetime_distribution.png / .svg  semi-log y, the largest N and 50, 20, 10, 5, 3
#                                            where present, plus exp(-x), x in [0,6] (Fig. 4.9)
#   slope_histograms.csv  N,bin_lo,bin_hi,count,density
#                                            histograms of the normalised slope length
#                                            s = l N / L after each merge (long format)
#       -> slope_histograms.png / .svg       heat map: x = s, y = N (log axis), colour = density
#                                            (Fig. 4.15)
#
# A file that is missing or holds no data rows is reported on stderr and its figure skipped.
# Bin values are plotted at the bin centre (bin_lo + bin_hi)/2. Bins with density 0 are left
# out of the semi-log lifetime plot. The colour scale of the heat map is capped at the largest
# density found for N >= 2, so that the one-heap state (all mass in one bin at s = 1/2) does not
# wash out the rest; denser cells are drawn in the top colour.

if (!exists("dir")) dir = "."

set datafile separator ','
set encoding utf8

# ---- helpers -------------------------------------------------------------------------------
# number of non-empty lines after the header (0 when the file is missing or unreadable)
ndata(f) = int(system(sprintf("tail -n +2 '%s' 2>/dev/null | grep -c '[^[:space:]]'", f)))
skipmsg(f) = sprintf("coarsen1d_ensemble.gp: %s missing or without data rows, figure skipped", f)

fontname = "DejaVu Sans"
# set terminal and output for extension ext ("png" or "svg")
set_out(name, ext) = sprintf("set terminal %s size 1000,750 enhanced font '%s,%d' %s; set output '%s/%s.%s'", \
    (ext eq "png" ? "pngcairo" : "svg"), fontname, (ext eq "png" ? 16 : 17), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'"), dir, name, ext)

min(a, b) = (a < b) ? a : b
max(a, b) = (a > b) ? a : b
# log-axis range padded by factor p; a degenerate range is widened to a factor 2 either side
loglo(a, b, p) = (a < b) ? a / p : a / 2.0
loghi(a, b, p) = (a < b) ? b * p : b * 2.0

logtics = "(1,2,3,5,10,20,30,50,100,200,300,500,1000,2000,5000,10000)"

# tics for a log axis over [ta, tb]: sets tl (tic list, used as eval("set xtics " . tl)) and tf (format);
# decades only for a span of more than tdec decades, else mantissas 1 2 5, or 1..9 for a span
# below tfine decades
tdec = 2.5; tfine = 1.0
logtic_cmd = 'tspan = log10(tb / ta); if (tspan > tdec) { tl = "autofreq"; tf = "10^{%T}" } else { tmant = (tspan > tfine) ? "1 2 5" : "1 2 3 4 5 6 7 8 9"; tl = ""; do for [tk = floor(log10(ta)) - 1 : ceil(log10(tb)) + 1] { do for [tm in tmant] { tl = tl . sprintf("%s%.12g", (strlen(tl) ? "," : "("), (tm + 0) * 10.0**tk) } }; tl = tl . ")"; tf = "%h" }'

# ============================================================================================
# 1. tau_N vs N
# ============================================================================================
f_tau = dir . "/tau_N.csv"
f_fit = dir . "/tau_N_fit.csv"
if (ndata(f_tau) == 0) {
    print skipmsg(f_tau)
} else {
    # valid rows only: count > 0 and mean_tau > 0 (x, y, stderr)
    set table $TAU separator comma
    plot f_tau every ::1 using 1:2:3 with table if ($4 > 0 && $2 > 0 && $1 > 0)
    unset table
    ntau = |$TAU|

    nfit = 0
    if (ndata(f_fit) > 0) {
        set table $FIT separator comma
        plot f_fit every ::1 using 1:2 with table if ($1 > 0 && $2 > 0)
        unset table
        nfit = |$FIT|
    }

    if (ntau == 0 && nfit == 0) {
        print "coarsen1d_ensemble.gp: tau_N.csv has no row with count > 0 and mean_tau > 0, figure skipped"
    } else {
        xmin = 1e300; xmax = -1e300; ymin = 1e300; ymax = -1e300
        if (ntau > 0) {
            # y range: points and bar ends; a lower bar end <= 0 is replaced by the point itself
            stats $TAU using 1 nooutput
            xmin = STATS_min; xmax = STATS_max
            stats $TAU using 2 nooutput
            ymin = STATS_min; ymax = STATS_max
            stats $TAU using ($2 + $3) nooutput
            ymax = max(ymax, STATS_max)
            stats $TAU using (($2 - $3) > 0 ? $2 - $3 : $2) nooutput
            ymin = min(ymin, STATS_min)
        }
        fitlabel = "power-law fit"
        if (nfit > 0) {
            stats $FIT using 1 nooutput
            fitNlo = STATS_min; fitNhi = STATS_max
            xmin = min(xmin, STATS_min); xmax = max(xmax, STATS_max)
            stats $FIT using 2 nooutput
            ymin = min(ymin, STATS_min); ymax = max(ymax, STATS_max)
            # exponent of the fitted power law from its first and last rows
            fit_first = 1
            stats $FIT using (fit_first ? (fx1 = $1, fy1 = $2, fit_first = 0) : 0, fx2 = $1, fy2 = $2, 0) nooutput
            if (nfit >= 2 && fitNhi > fitNlo && fx1 != fx2) {
                fitexp = log(fy2 / fy1) / log(fx2 / fx1)
                fitlabel = sprintf("power-law fit  τ_N ∝ N^{%.2f}  (N = %g–%g)", fitexp, fitNlo, fitNhi)
            } else {
                fitlabel = sprintf("power-law fit (N = %g)", fitNlo)
            }
        }

        do for [ext in "png svg"] {
            eval set_out("tau_N", ext)
            set title "mean lifetime of the N-heap state"
            set xlabel "N"
            set ylabel "τ_N [L^2/C]"
            set logscale xy
            eval("set xtics " . logtics)
            set mxtics default
            set xrange [loglo(xmin, xmax, 1.25):loghi(xmin, xmax, 1.25)]
            ta = loglo(ymin, ymax, 1.6); tb = loghi(ymin, ymax, 1.6)
            eval(logtic_cmd)
            eval("set ytics " . tl)
            set format y tf
            set yrange [ta:tb]
            set grid xtics ytics mytics lc rgb "#dddddd" lw 1
            set key top right box opaque spacing 1.3
            set bars small
            set style line 1 lc rgb "#000000" pt 6 ps 1.2 lw 1.5
            set style line 2 lc rgb "#d62728" lw 2.5 pt 7 ps 1.2
            if (ntau > 0 && nfit >= 2) {
                plot $TAU using 1:2:(($2 - $3) > 0 ? $2 - $3 : $2):($2 + $3) with yerrorbars ls 1 \
                         title "ensemble mean ± std. error", \
                     $FIT using 1:2 with lines ls 2 title fitlabel
            }
            if (ntau > 0 && nfit == 1) {
                plot $TAU using 1:2:(($2 - $3) > 0 ? $2 - $3 : $2):($2 + $3) with yerrorbars ls 1 \
                         title "ensemble mean ± std. error", \
                     $FIT using 1:2 with points ls 2 title fitlabel
            }
            if (ntau > 0 && nfit == 0) {
                plot $TAU using 1:2:(($2 - $3) > 0 ? $2 - $3 : $2):($2 + $3) with yerrorbars ls 1 \
                         title "ensemble mean ± std. error"
            }
            if (ntau == 0) {
                plot $FIT using 1:2 with linespoints ls 2 title fitlabel
            }
            unset output
        }
        reset
        set datafile separator ','
    }
}

# ============================================================================================
# 2. <N>(t)
# ============================================================================================
f_nt = dir . "/N_of_t.csv"
if (ndata(f_nt) == 0) {
    print skipmsg(f_nt)
} else {
    set table $NT separator comma
    plot f_nt every ::1 using 1:2 with table if ($1 > 0 && $2 > 0)
    unset table
    if (|$NT| == 0) {
        print "coarsen1d_ensemble.gp: N_of_t.csv has no row with t > 0 and mean_N > 0, figure skipped"
    } else {
        stats $NT using 1 nooutput
        txmin = STATS_min; txmax = STATS_max
        stats $NT using 2 nooutput
        nymin = STATS_min; nymax = STATS_max
        # last data point (file order) anchors the reference slope
        stats $NT using (t_last = $1, n_last = $2, 0) nooutput
        ref(t) = n_last * (t / t_last)**(-0.5)
        ntpi = max(1, int(|$NT| / 40))

        do for [ext in "png svg"] {
            eval set_out("N_of_t", ext)
            set title "mean number of heaps vs time"
            set xlabel "t [L^2/C]"
            set ylabel "⟨N⟩"
            set logscale xy
            ta = loglo(txmin, txmax, 1.5); tb = loghi(txmin, txmax, 1.5)
            eval(logtic_cmd)
            eval("set xtics " . tl)
            set format x tf
            set xrange [ta:tb]
            eval("set ytics " . logtics)
            set mytics default
            set yrange [loglo(nymin, nymax, 1.3):loghi(nymin, nymax, 1.3)]
            set grid xtics ytics lc rgb "#dddddd" lw 1
            set key top right box opaque spacing 1.3
            set samples 400
            plot $NT using 1:2 with linespoints lc rgb "#000000" lw 2 pt 7 ps 0.5 pi ntpi \
                     title "ensemble mean ⟨N⟩(t)", \
                 ref(x) with lines dt 2 lw 2 lc rgb "#1f77b4" title "reference slope ∝ t^{-1/2}"
            unset output
        }
        reset
        set datafile separator ','
    }
}

# ============================================================================================
# 3. distribution of tau_N / <tau_N>
# ============================================================================================
f_ld = dir . "/lifetime_distribution.csv"
if (ndata(f_ld) == 0) {
    print skipmsg(f_ld)
} else {
    # pre-pass: collect the N values present, and the largest / smallest
    Nlist = " "; Nbig = -1; Nsmall = 1e300
    addN(n) = (n > Nbig ? (Nbig = n) : 0, n < Nsmall ? (Nsmall = n) : 0, \
               strstrt(Nlist, sprintf(" %d ", n)) == 0 ? (Nlist = Nlist . sprintf("%d ", n)) : 0, 0)
    hasN(n) = strstrt(Nlist, sprintf(" %d ", n)) > 0
    set table $LD separator comma
    plot f_ld every ::1 using 1:(($2 + $3) / 2):4:(addN(int($1))) with table if ($4 > 0)
    unset table
    if (|$LD| == 0) {
        print "coarsen1d_ensemble.gp: lifetime_distribution.csv has no bin with density > 0, figure skipped"
    } else {
        # selection: the largest N, then 50, 20, 10, 5, 3 where present (largest to smallest);
        # if that leaves only one value, add the smallest N present
        sel = sprintf("%d", Nbig)
        do for [n in "50 20 10 5 3"] {
            if (hasN(n + 0) && (n + 0) != Nbig) { sel = sel . " " . n }
        }
        if (words(sel) == 1 && Nsmall != Nbig) { sel = sel . sprintf(" %d", Nsmall) }
        nsel = words(sel)
        # light (large N) to dark (small N), as in the thesis
        cols = "#9ecae1 #6baed6 #4292c6 #2171b5 #08519c #08306b #000000"
        colof(i) = (nsel == 1) ? "#08519c" : word(cols, 1 + int(floor((i - 1) * 6.0 / (nsel - 1) + 0.5)))
        ptof(i) = int(word("7 5 9 11 13 15 4", 1 + (i - 1) % 7))

        do for [ext in "png svg"] {
            eval set_out("lifetime_distribution", ext)
            set title "distribution of the lifetime of the N-heap state"
            set xlabel "τ_N / ⟨τ_N⟩"
            set ylabel "probability density"
            set logscale y
            set format y "10^{%T}"
            set xrange [0:6]
            set xtics 1
            set grid xtics ytics lc rgb "#dddddd" lw 1
            set key top right box opaque spacing 1.2
            set samples 300
            plot for [i = 1:nsel] $LD using 2:(int($1) == word(sel, i) + 0 ? $3 : NaN) \
                     with linespoints lw 1.5 pt ptof(i) ps 1.0 lc rgb colof(i) \
                     title sprintf("N = %s", word(sel, i)), \
                 exp(-x) with lines dt 2 lw 2.5 lc rgb "#d62728" title "exp(−x)"
            unset output
        }
        reset
        set datafile separator ','
    }
}

# ============================================================================================
# 4. slope-length histograms as a heat map
# ============================================================================================
f_sh = dir . "/slope_histograms.csv"
if (ndata(f_sh) == 0) {
    print skipmsg(f_sh)
} else {
    # cells: x from bin_lo to bin_hi, y from N - 1/2 to N + 1/2 (consecutive N tile the log axis);
    # above N = 200 every shstep(N)-th N only, its cell that many rows high (about 230 rows a
    # decade: a figure of N0 = 10^4 then draws 30,000 cells, not 490,000)
    shstep(n) = (n < 200 ? 1 : int(n / 100))
    set table $SH separator comma
    plot f_sh every ::1 using 1:2:3:5 with table if ($1 > 0 && $3 > $2 && $5 == $5 && int($1) % shstep($1) == 0)
    unset table
    if (|$SH| == 0) {
        print "coarsen1d_ensemble.gp: slope_histograms.csv has no usable row, figure skipped"
    } else {
        stats $SH using 1 nooutput
        shNmin = STATS_min; shNmax = STATS_max
        stats $SH using 2 nooutput
        sxmin = STATS_min
        stats $SH using 3 nooutput
        sxmax = STATS_max
        stats $SH using 4 nooutput
        dmax = STATS_max
        # cap the colour scale at the largest density with N >= 2 (see header)
        cbtop = dmax
        set table $SH2 separator comma
        plot $SH using 1:4 with table if ($1 >= 2)
        unset table
        if (|$SH2| > 0) {
            stats $SH2 using 2 nooutput
            if (STATS_max > 0) { cbtop = STATS_max }
        }
        if (cbtop <= 0) { cbtop = 1 }

        do for [ext in "png svg"] {
            eval set_out("slope_histograms", ext)
            set title "slope-length distribution during coarsening"
            set xlabel "normalised slope length  s = l N / L"
            set ylabel "N"
            set cblabel "probability density"
            set logscale y
            eval("set ytics " . logtics)
            set mytics default
            set xrange [sxmin:sxmax]
            set yrange [(shNmin - 0.5):(shNmax + 0.5)]
            set cbrange [0:cbtop]
            set xtics 0.1
            set palette defined (0 "#ffffff", 0.15 "#fff3b0", 0.35 "#fdb24c", 0.6 "#e34a33", \
                                 0.85 "#7a0177", 1 "#1a0033")
            set colorbox
            set tics front
            set border front
            set key off
            # each cell overlaps its neighbours by 6 % so that anti-aliasing leaves no seams
            plot $SH using (($2 + $3) / 2):1:($2 - 0.06 * ($3 - $2)):($3 + 0.06 * ($3 - $2)):($1 - 0.56 * shstep($1)):($1 + 0.56 * shstep($1)):4 \
                 with boxxyerror fs solid 1.0 noborder fc palette notitle
            unset output
        }
        reset
        set datafile separator ','
    }
}
