# written by capsule study coverage; redraw with `gnuplot coverage.gp`
# templates: /work/main/data/gnuplot
set encoding utf8
reset
set terminal pngcairo size 1100,450 enhanced font 'Sans,11'
set output 'coverage.png.part'
# coverage: the answers of capsule infer against the truth of the coverage study's runs, with
# their 68 % intervals (the posterior over the database): Ca (left), a/ell (right), one bar
# per noisy draw, spread a little in x by draw. From coverage.csv (size_ratio, ca, draw,
# status, size_ratio_answer, ..., ca_answer (7), ..., size_ratio_lo68 (15), size_ratio_hi68,
# ca_lo68 (17), ca_hi68). capsule fills in TITLE between at signs.
set datafile separator ','
set multiplot layout 1,2 title 'capsule infer against 30 off-grid runs of its database (level 2, plain membrane)'
set grid
set key top left
ok(c) = (column(3) > 0 && strcol(4) eq 'ok') ? c : 1/0
set logscale xy
set xrange [0.004:0.2]
set yrange [0.002:0.4]
set xlabel 'Ca of the run'
set ylabel 'Ca answered (68 % interval)'
plot 'coverage.csv' every ::1 using (ok($2 * (1 + 0.012 * ($3 - 10)))):7:17:18 \
       with yerrorbars pt 7 ps 0.3 lc rgb '#1f77b4' title 'draws with noise', \
     x with lines lc rgb 'black' dt 2 title 'exact'
unset logscale
set xrange [0.68:1.17]
set yrange [0.6:1.25]
set xlabel 'a / ell of the run'
set ylabel 'a / ell answered (68 % interval)'
plot 'coverage.csv' every ::1 using (ok($1 + 0.0006 * ($3 - 10))):5:15:16 \
       with yerrorbars pt 7 ps 0.3 lc rgb '#d62728' title 'draws with noise', \
     x with lines lc rgb 'black' dt 2 title 'exact'
unset multiplot
unset output
system "mv -f 'coverage.png.part' 'coverage.png'"
reset
set terminal pdfcairo size 7.5in,3.2in enhanced font 'Sans,9'
set output 'coverage.pdf.part'
# coverage: the answers of capsule infer against the truth of the coverage study's runs, with
# their 68 % intervals (the posterior over the database): Ca (left), a/ell (right), one bar
# per noisy draw, spread a little in x by draw. From coverage.csv (size_ratio, ca, draw,
# status, size_ratio_answer, ..., ca_answer (7), ..., size_ratio_lo68 (15), size_ratio_hi68,
# ca_lo68 (17), ca_hi68). capsule fills in TITLE between at signs.
set datafile separator ','
set multiplot layout 1,2 title 'capsule infer against 30 off-grid runs of its database (level 2, plain membrane)'
set grid
set key top left
ok(c) = (column(3) > 0 && strcol(4) eq 'ok') ? c : 1/0
set logscale xy
set xrange [0.004:0.2]
set yrange [0.002:0.4]
set xlabel 'Ca of the run'
set ylabel 'Ca answered (68 % interval)'
plot 'coverage.csv' every ::1 using (ok($2 * (1 + 0.012 * ($3 - 10)))):7:17:18 \
       with yerrorbars pt 7 ps 0.3 lc rgb '#1f77b4' title 'draws with noise', \
     x with lines lc rgb 'black' dt 2 title 'exact'
unset logscale
set xrange [0.68:1.17]
set yrange [0.6:1.25]
set xlabel 'a / ell of the run'
set ylabel 'a / ell answered (68 % interval)'
plot 'coverage.csv' every ::1 using (ok($1 + 0.0006 * ($3 - 10))):5:15:16 \
       with yerrorbars pt 7 ps 0.3 lc rgb '#d62728' title 'draws with noise', \
     x with lines lc rgb 'black' dt 2 title 'exact'
unset multiplot
unset output
system "mv -f 'coverage.pdf.part' 'coverage.pdf'"
