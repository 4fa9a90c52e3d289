# camax: Ca_max of both models against a / R (camax.dat, whitespace-separated, one block
# per model and mesh level: a/R, mid-bracket, steady bound, unsteady bound, then the 3D
# over axisymmetric ratio with its range, -1 where there is none). capsule fills in
# BRACKETS and RATIOS (the plot clauses of the two panels), each between at signs.
set multiplot layout 1,2 title 'Ca_{max}, circular pore (bracket: steady to elongating)'
set xlabel 'a / R'
set key top right
set grid
set offsets 0.05, 0.05, 0, 0
set ylabel 'Ca_{max} = {/Symbol m} V / G_s'
plot @BRACKETS@
set ylabel 'Ca_{max} 3D / axisymmetric'
set yrange [0.9:1.7]
plot 1.1 with lines dt 2 lc rgb 'black' title 'paper: about 1.1'@RATIOS@
unset multiplot
