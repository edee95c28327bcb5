# coarsen2d_snapshots.gp -- top views of one realisation of the 2D cone model at a few times: the
# heap cells, the apexes and their velocities.
#
# Usage:  gnuplot -e "dir='/abs/path/to/folder'; box=1.0" scripts/figures/coarsen2d_snapshots.gp
#
# Reads from the folder `dir` (comma separated, one header line), in the square box [0,box]^2
# (box defaults to 1):
#
#   snapshot_cells.csv  snapshot,t,heap,x,y
#       the boundary of each heap's cell as a closed polygon: consecutive rows with the same
#       (snapshot, heap) are its vertices in order, the first one not repeated at the end
#   snapshot_heaps.csv  snapshot,t,heap,x,y,h,vx,vy
#       apex position, height and velocity of each heap at each snapshot
#
# and writes into the same folder:
#
#   coarsen2d_snapshots.png / coarsen2d_snapshots.svg
#       one square panel per snapshot (integer index, in increasing order; 1 to 3 in a row, 4 as
#       2x2, 5 or 6 as 2x3, later ones left out), titled with its time and number of heaps: the
#       cell outlines, filled lighter to darker with the height of their heap, the apexes as dots
#       growing with the height (same scale in all panels), and the apex velocities as arrows,
#       scaled in each panel so that the fastest heap's arrow is 0.12 box long.
#
# A missing file or one without data rows is reported on stderr and the panels go without what
# it holds; when both are, nothing is drawn.

if (!exists("dir")) dir = "."
if (!exists("box")) box = 1.0
box = box + 0.0  # nvs passes it as a string

set encoding utf8

# a string quoted for the shell, so that file names with a ' in them still work in system()
shq(s) = "'" . shq_body(s) . "'"
shq_body(s) = (shq_at = strstrt(s, "'")) == 0 ? s : s[1:shq_at - 1] . "'\\''" . shq_body(s[shq_at + 1:])
ndata(f) = int(system(sprintf("tail -n +2 %s 2>/dev/null | grep -c '[^[:space:]]'", shq(f))))

fontname = "DejaVu Sans"
# the output path goes through the variable out_path rather than into the command text, so that
# quotes in dir cannot break the command
set_out(name, ext, w, h) = (out_path = sprintf("%s/%s.%s", dir, name, ext), \
    sprintf("set terminal %s size %d,%d enhanced font '%s,%d' %s; set output out_path", \
    (ext eq "png" ? "pngcairo" : "svg"), w, h, fontname, (ext eq "png" ? 14 : 15), \
    (ext eq "png" ? "notransparent" : "fixed background rgb 'white'")))

# awk, run on the heaps file then the cells file (/dev/null for a missing one), writes gnuplot
# (rows are kept in arrays and printed at the end: appending to one string per panel is quadratic)
# commands: per panel k a datablock $Ck of closed cell polygons (x y h, one blank line between
# polygons) and $Hk of apexes (x y h pointsize dx dy, the arrow scaled for the panel), and the
# word lists st (times), sn (heap counts), snc and snh (rows in $Ck and $Hk), with nsnap panels
prep = '\
function addsnap(s, t) { if (!(s in tof)) { tof[s] = t; ns++; key[ns] = s } } \
function closepoly() { if (prev != "") { cl[ps, ++nl[ps]] = fx " " fy " " fh; cl[ps, ++nl[ps]] = "" } } \
{ sub(/\r$/, "") } \
FNR == 1 || NF < 5 { next } \
FILENAME == ARGV[1] { s = $1 + 0; addsnap(s, $2); n = ++nh[s]; \
    hx[s, n] = $4; hy[s, n] = $5; hh[s, n] = $6; hvx[s, n] = $7; hvy[s, n] = $8; \
    v = sqrt($7 * $7 + $8 * $8); if (v > vmax[s]) vmax[s] = v; if ($6 > hmax) hmax = $6; \
    hof[s, $3 + 0] = $6; next } \
{ s = $1 + 0; addsnap(s, $2); k = s SUBSEP ($3 + 0); h = (k in hof) ? hof[k] : 0; \
  if (k != prev) { closepoly(); prev = k; ps = s; fx = $4; fy = $5; fh = h; \
      if (!(k in seen)) { seen[k] = 1; ncell[s]++ } } \
  cl[s, ++nl[s]] = $4 " " $5 " " h; nc[s]++ } \
END { closepoly(); \
  for (i = 2; i <= ns; i++) for (j = i; j > 1 && key[j - 1] > key[j]; j--) { x = key[j]; key[j] = key[j - 1]; key[j - 1] = x } \
  if (ns > 6) { printf "print \"coarsen2d_snapshots.gp: %d snapshots, only the first 6 drawn\"\n", ns; ns = 6 } \
  st = sn = snc = snh = ""; \
  for (i = 1; i <= ns; i++) { s = key[i]; \
    printf "$C%d << EOD\n", i; for (n = 1; n <= nl[s]; n++) print cl[s, n]; \
    printf "EOD\n$H%d << EOD\n", i; \
    for (n = 1; n <= nh[s]; n++) { sc = (vmax[s] > 0) ? 0.12 * box / vmax[s] : 0; \
      printf "%s %s %s %.6g %.9g %.9g\n", hx[s, n], hy[s, n], hh[s, n], \
          (hmax > 0 ? 0.5 + 2.0 * hh[s, n] / hmax : 1.0), hvx[s, n] * sc, hvy[s, n] * sc } \
    print "EOD"; \
    st = st " " sprintf("%.4g", tof[s]); sn = sn " " (nh[s] > 0 ? nh[s] : ncell[s] + 0); \
    snc = snc " " (nc[s] + 0); snh = snh " " (nh[s] + 0) } \
  printf "nsnap = %d; hmax = %.9g\nst = \"%s\"; sn = \"%s\"; snc = \"%s\"; snh = \"%s\"\n", \
      ns, hmax, st, sn, snc, snh }'

f_c = dir . "/snapshot_cells.csv"
f_h = dir . "/snapshot_heaps.csv"
have_c = ndata(f_c) > 0
have_h = ndata(f_h) > 0
if (!have_c && !have_h) {
    print sprintf("coarsen2d_snapshots.gp: %s and %s missing or without data rows, figure skipped", f_c, f_h)
} else {
    if (!have_c) { print sprintf("coarsen2d_snapshots.gp: %s missing or without data rows, cells left out", f_c) }
    if (!have_h) { print sprintf("coarsen2d_snapshots.gp: %s missing or without data rows, apexes left out", f_h) }
    load "< " . sprintf("awk -F, -v box=%.17g %s %s %s", box, shq(prep), \
        (have_h ? shq(f_h) : "/dev/null"), (have_c ? shq(f_c) : "/dev/null"))

    # layout from the number of panels: 1..3 in a row, 4 as 2x2, 5 or 6 as 2x3
    nrow = (nsnap <= 3) ? 1 : 2
    ncol = (nsnap <= 3) ? nsnap : (nsnap == 4 ? 2 : 3)
    set datafile separator whitespace
    # cells filled light (low heap) to somewhat darker (high heap), the same scale in all panels
    set palette defined (0 "#fbfaf3", 1 "#dcc68c")
    set cbrange [0 : (hmax > 0 ? hmax : 1)]
    unset colorbox
    set style fill solid 1.0 noborder
    set key off
    set size ratio -1
    set xrange [0:box]
    set yrange [0:box]
    set xtics out nomirror 0.25 * box
    set ytics out nomirror 0.25 * box
    set format x "%g"
    set format y "%g"
    set xlabel "x" offset 0, 0.5
    set ylabel "y" offset 1, 0
    set border lw 1.2

    do for [ext in "png svg"] {
        eval set_out("coarsen2d_snapshots", ext, 80 + 440 * ncol, 80 + 470 * nrow)
        set multiplot layout nrow, ncol title "2D cone model: top views of one realisation"
        do for [k = 1 : nsnap] {
            set title sprintf("t = %s  (N = %s)", word(st, k), word(sn, k))
            # the plot command, leaving out what the panel has no rows for (an invisible point
            # keeps the frame and title of an empty panel)
            cmd = "plot 1e300 notitle"
            if (int(word(snc, k)) > 0) {
                cmd = cmd . sprintf(", $C%d using 1:2:3 with filledcurves closed fc palette", k) \
                          . sprintf(", $C%d using 1:2 with lines lw 1 lc rgb '#303030'", k)
            }
            if (int(word(snh, k)) > 0) {
                cmd = cmd . sprintf(", $H%d using 1:2:($5 == 0 && $6 == 0 ? NaN : $5):6 with vectors", k) \
                          . " head filled size screen 0.008,20 lw 1.5 lc rgb '#d62728'" \
                          . sprintf(", $H%d using 1:2:4 with points pt 7 ps variable lc rgb '#1f3b73'", k)
            }
            eval(cmd)
        }
        unset multiplot
        unset output
    }
}
