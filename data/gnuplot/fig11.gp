# figure 11 of the paper: L, L_a and v_O over Ca at one a/ell in both pores, from
# fig11_square.csv and fig11_circle.csv (columns ca, length, axial_length, velocity).
# capsule fills in TITLE.
set datafile separator ','
set multiplot layout 1,2 title '@TITLE@'
set xlabel 'Ca'
set key top left
set ylabel 'L / ell, L_a / ell'
plot 'fig11_square.csv' skip 1 using 1:2 with linespoints lw 2 pt 7 lc rgb '#c0392b' title 'L, square', \
     '' skip 1 using 1:3 with linespoints lw 2 pt 6 lc rgb '#c0392b' title 'L_a, square', \
     'fig11_circle.csv' skip 1 using 1:2 with linespoints lw 2 dt 2 pt 7 lc rgb '#1f4e9c' title 'L, circle', \
     '' skip 1 using 1:3 with linespoints lw 2 dt 2 pt 6 lc rgb '#1f4e9c' title 'L_a, circle'
set ylabel 'v_O / V'
plot 'fig11_square.csv' skip 1 using 1:4 with linespoints lw 2 pt 7 lc rgb '#c0392b' title 'square', \
     'fig11_circle.csv' skip 1 using 1:4 with linespoints lw 2 dt 2 pt 7 lc rgb '#1f4e9c' title 'circle'
unset multiplot
