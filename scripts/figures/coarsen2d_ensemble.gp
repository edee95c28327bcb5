# coarsen2d_ensemble.gp -- tau_N of the 2D cone model against N (thesis Fig. 4.13).
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'" scripts/figures/coarsen2d_ensemble.gp
#
# Reads from the folder `dir` (comma separated, one header line):
#   tau_N.csv      N,mean_tau,stderr,count
#   tau_N_fit.csv  N,tau_fit   (the fitted power law over the fit range; may be empty)
# and writes tau_N.png / tau_N.svg beside them: log-log tau_N with standard-error bars and the fit.
# A missing or empty tau_N.csv is reported on stderr and nothing is drawn.

if (!exists("dir")) dir = "."
set datafile separator ','
ndata(f) = int(system(sprintf("tail -n +2 '%s' 2>/dev/null | grep -c '[^[:space:]]'", f)))
f_tau = dir . "/tau_N.csv"
f_fit = dir . "/tau_N_fit.csv"
if (ndata(f_tau) == 0) {
    print sprintf("coarsen2d_ensemble.gp: %s missing or without data rows, figure skipped", f_tau)
} else {
    do for [ext in "png svg"] {
        if (ext eq "png") { set terminal pngcairo size 900,700 enhanced font "DejaVu Sans,15" } \
        else { set terminal svg size 900,700 enhanced font "DejaVu Sans,16" background rgb "white" }
        set output dir . "/tau_N." . ext
        set logscale xy
        set grid xtics ytics lc rgb "#dddddd"
        set xlabel "N (heaps)"
        set ylabel "{/Symbol t}_N  [L^2/C]"
        set title "mean lifetime of the N-heap state, 2D cone model"
        set key top right
        if (ndata(f_fit) > 0) {
            plot f_tau every ::1 using 1:2:3 with yerrorbars pt 7 ps 1.1 lc rgb "#1f77b4" title "model", \
                 f_fit every ::1 using 1:2 with lines lw 2 lc rgb "#d62728" title "power-law fit"
        } else {
            plot f_tau every ::1 using 1:2:3 with yerrorbars pt 7 ps 1.1 lc rgb "#1f77b4" title "model"
        }
        unset output
    }
}
