# stability: the largest stable fixed RK4 step against Ca per mesh (left) and the constant
# of eq. (2.17), dt_max / (dh_C Ca), against the element size per Ca (right), from
# stability.csv (dimension, mesh_level, ca, dh, dt_stable, dt_unstable, c_2_17, runs).
# capsule fills in STEPS and CONSTANTS (the plot clauses of the two panels), each between
# at signs.
set datafile separator ','
set multiplot layout 1,2 title 'Largest stable RK4 step, a / R = 1.1 (eq. 2.17: V{/Symbol D}t / R < C {/Symbol D}h_C Ca)'
set logscale xy
set grid
set key top left
set xrange [0.005:0.2]
set xlabel 'Ca'
set ylabel 'V {/Symbol D}t_{max} / R'
plot @STEPS@
set xlabel '{/Symbol D}h_C / R'
set ylabel 'V {/Symbol D}t_{max} / (R {/Symbol D}h_C Ca)'
unset logscale y
set xrange [0.02:1]
set yrange [0:1.5]
set key top right
plot @CONSTANTS@
unset multiplot
