# convergence: the 3D model against the axisymmetric model under mesh refinement,
# log-log against the 3D element size dh (in R = ell): |3D / axisym - 1| of L, v, dP and
# tau1_max (left) and the profile gaps in ell (right), a point type per case. capsule fills
# in REFERENCE (the axisymmetric mesh), LEFT and RIGHT (the plot clauses), each between at signs.
set datafile separator ','
set multiplot layout 1,2 title '3D under mesh refinement against axisymmetric @REFERENCE@, a / R and Ca as in the key'
set grid
set logscale xy
set format y '10^{%L}'
set key bottom right font ',8'
set xlabel 'element size dh / R'
set ylabel '|3D / axisym - 1|'
plot @LEFT@
set ylabel 'profile gap / R'
plot @RIGHT@
unset multiplot
