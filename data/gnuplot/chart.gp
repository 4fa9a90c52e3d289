# chart: both models over Ca on one circular-pore scene (chart.csv, one row per Ca: the
# axisymmetric column of each quantity, then the 3D one). capsule fills in SIZE_RATIO and
# LEVEL (the 3D mesh level) and MEMBRANE (plain or tension-field), each between at signs.
set datafile separator ','
set multiplot layout 2,2 title 'a / R = @SIZE_RATIO@, circular pore, @MEMBRANE@ membrane: axisymmetric (level 3) and 3D (level @LEVEL@)'
set xlabel 'Ca'
set key top left
set ylabel 'length L / R'
plot 'chart.csv' skip 1 using 1:2 with linespoints lw 2 pt 7 lc rgb '#1f4e9c' title 'axisymmetric', '' skip 1 using 1:3 with linespoints lw 2 pt 6 lc rgb '#c0392b' title '3D'
set ylabel 'axial length L_a / R'
plot 'chart.csv' skip 1 using 1:4 with linespoints lw 2 pt 7 lc rgb '#1f4e9c' title 'axisymmetric', '' skip 1 using 1:5 with linespoints lw 2 pt 6 lc rgb '#c0392b' title '3D'
set ylabel 'velocity v_O / V'
plot 'chart.csv' skip 1 using 1:6 with linespoints lw 2 pt 7 lc rgb '#1f4e9c' title 'axisymmetric', '' skip 1 using 1:7 with linespoints lw 2 pt 6 lc rgb '#c0392b' title '3D'
set ylabel '{/Symbol t}_1 max / G_s'
plot 'chart.csv' skip 1 using 1:8 with linespoints lw 2 pt 7 lc rgb '#1f4e9c' title 'axisymmetric', '' skip 1 using 1:9 with linespoints lw 2 pt 6 lc rgb '#c0392b' title '3D'
unset multiplot
