# infer_region: where capsule infer puts the capsule in (a/ell, Ca), over the database's chart:
# the posterior's grid points within chi^2_min + 2.30 and + 6.18 (the 68.3 % and 95.4 % regions
# of two parameters), the database's runs, the best fit and any other solutions. From
# posterior.csv (size_ratio, ca, delta_chi2), chart.csv (size_ratio, ca) and answer.csv
# (size_ratio, ca, other: 0 the best fit, 1 another solution). capsule fills in TITLE between
# at signs.
set datafile separator ','
set title '@TITLE@' noenhanced
set logscale y
set xlabel 'a / ell'
set ylabel 'Ca'
set grid
set key outside right top
plot 'posterior.csv' every ::1 using 1:($3 <= 6.18 ? $2 : 1/0) \
       with points pt 5 ps 0.35 lc rgb '#c6dbef' title '95 % region', \
     '' every ::1 using 1:($3 <= 2.30 ? $2 : 1/0) \
       with points pt 5 ps 0.35 lc rgb '#4292c6' title '68 % region', \
     'chart.csv' every ::1 using 1:2 with points pt 6 ps 0.7 lc rgb '#525252' title 'database runs', \
     'answer.csv' every ::1 using 1:($3 == 0 ? $2 : 1/0) \
       with points pt 7 ps 1.4 lc rgb '#d62728' title 'best fit', \
     '' every ::1 using 1:($3 == 1 ? $2 : 1/0) \
       with points pt 9 ps 1.4 lc rgb '#ff7f0e' title 'other solutions'
