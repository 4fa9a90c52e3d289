# film: the thin-film limit, velocity (left) and volume error (right) against a / R per
# mesh, steady runs only, from film.csv (size_ratio, dimension, mesh_level, wall_mesh,
# steady, velocity, volume, film, wall_seconds, ca). capsule fills in CA, VELOCITY and
# VOLUME (the plot clauses of the two panels), each between at signs.
set datafile separator ','
set multiplot layout 1,2 title 'Thin-film limit, Ca = @CA@'
set grid
set key top left
set xlabel 'a / R'
set ylabel 'velocity v_O / V'
plot @VELOCITY@
set ylabel '|volume - 1|'
set logscale y
set format y '10^{%L}'
plot @VOLUME@
unset multiplot
