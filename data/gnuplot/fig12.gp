# figure 12 of the paper: the square-pore charts over Ca, one curve per a/ell, from
# fig12.csv (one block per a/ell; columns size_ratio, ca, length, parachute_depth,
# apparent_minus_actual, velocity). capsule fills in TITLE and RATIOS (the a/ell of the
# blocks, in order).
set datafile separator ','
ratios = '@RATIOS@'
n = words(ratios)
set multiplot layout 2,2 title '@TITLE@'
set xlabel 'Ca'
set key outside right font ',9' title 'a / ell'
set palette defined (0 '#1f4e9c', 0.5 '#2ca02c', 1 '#c0392b')
unset colorbox
col(i) = (n > 1) ? (i - 1.0) / (n - 1.0) : 0
set ylabel 'L / ell'
plot for [i=1:n] 'fig12.csv' index (i-1) using 2:3 with linespoints lw 2 pt 7 ps 0.6 lc palette frac col(i) title word(ratios, i)
set ylabel '(L - L_a) / ell'
plot for [i=1:n] 'fig12.csv' index (i-1) using 2:4 with linespoints lw 2 pt 7 ps 0.6 lc palette frac col(i) title word(ratios, i)
set ylabel '(a_{app} - a) / ell'
plot for [i=1:n] 'fig12.csv' index (i-1) using 2:5 with linespoints lw 2 pt 7 ps 0.6 lc palette frac col(i) title word(ratios, i)
set ylabel 'v_O / V'
plot for [i=1:n] 'fig12.csv' index (i-1) using 2:6 with linespoints lw 2 pt 7 ps 0.6 lc palette frac col(i) title word(ratios, i)
unset multiplot
