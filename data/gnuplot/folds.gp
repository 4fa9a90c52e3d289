# folds: the 3D hoop tension in the compression zone (grey, from the axisymmetric run)
# against theta / pi (left) and the 3D cross-sections r(phi) at z = 0 about the
# axisymmetric radius (right). capsule fills in SIZE_RATIO, CA, ZONE_LO, ZONE_HI (the
# compression zone in theta / pi), RADIUS (the axisymmetric radius at z = 0), TENSIONS and
# SECTIONS (the plot clauses of the 3D runs), each between at signs.
set datafile separator ','
set multiplot layout 1,2 title 'Hoop tension in the compression zone, a / R = @SIZE_RATIO@, Ca = @CA@'
set grid
set key bottom left
set object 1 rect from @ZONE_LO@, graph 0 to @ZONE_HI@, graph 1 fc rgb '#dddddd' fs solid 0.5 behind
set xlabel '{/Symbol q} / {/Symbol p}'
set ylabel '{/Symbol t}_2 / G_s'
set xrange [0:1]
plot 'axisym_l3/profile.csv' skip 1 using 1:5 with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric, level 3'@TENSIONS@
unset object 1
set xlabel '{/Symbol f} / {/Symbol p} (z = 0)'
set ylabel 'r / R'
set xrange [-1:1]
set yrange [0.7:0.97]
set key top center horizontal
plot @RADIUS@ with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric, level 3'@SECTIONS@
unset multiplot
