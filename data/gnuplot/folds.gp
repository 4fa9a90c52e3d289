# folds: the 3D hoop tension in the compression zone (grey, from the axisymmetric run)
# against theta / pi (top left), the 3D cross-sections r(phi) at z = 0 about the
# axisymmetric radius (top right), the yz profiles (bottom left, colours as in the other
# panels) and tau1 (bottom right);
# plain membranes solid, tension-field ones dashed. capsule fills in SIZE_RATIO, CA,
# ZONE_LO, ZONE_HI (the compression zone in theta / pi), RADIUS (the axisymmetric radius at
# z = 0), TENSIONS, SECTIONS, PROFILES and TAU1 (the plot clauses of the 3D runs), each
# between at signs.
set datafile separator ','
set multiplot layout 2,2 title 'Folds and the tension-field membrane, a / R = @SIZE_RATIO@, Ca = @CA@'
set grid
set key bottom left
set object 1 rect from @ZONE_LO@, graph 0 to @ZONE_HI@, graph 1 fc rgb '#dddddd' fs solid 0.5 behind
set xlabel '{/Symbol q} / {/Symbol p}'
set ylabel '{/Symbol t}_2 / G_s'
set xrange [0:1]
plot 'axisym_l4/profile.csv' skip 1 using 1:5 with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric plain, level 4', \
     'axisym_tf_l4/profile.csv' skip 1 using 1:5 with lines lw 3 dt 2 lc rgb '#5d8fd6' title 'axisymmetric tension-field'@TENSIONS@
unset object 1
set xlabel '{/Symbol f} / {/Symbol p} (z = 0)'
set ylabel 'r / R'
set xrange [-1:1]
set yrange [0.7:0.97]
set key top center horizontal
plot @RADIUS@ with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric plain, level 3'@SECTIONS@
set xlabel 'z / R'
set ylabel 'y / R'
set autoscale x
set yrange [0:1]
set size ratio -1
unset key
plot 'axisym_l4/profile.csv' skip 1 using 3:2 with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric plain', \
     'axisym_tf_l4/profile.csv' skip 1 using 3:2 with lines lw 3 dt 2 lc rgb '#5d8fd6' title 'axisymmetric tension-field'@PROFILES@
set size noratio
set key
set xlabel '{/Symbol q} / {/Symbol p}'
set ylabel '{/Symbol t}_1 / G_s'
set xrange [0:1]
set autoscale y
set key bottom left
plot 'axisym_l4/profile.csv' skip 1 using 1:4 with lines lw 3 lc rgb '#1f4e9c' title 'axisymmetric plain', \
     'axisym_tf_l4/profile.csv' skip 1 using 1:4 with lines lw 3 dt 2 lc rgb '#5d8fd6' title 'axisymmetric tension-field'@TAU1@
unset multiplot
