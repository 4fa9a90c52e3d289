# fig5b: 3D cross-profiles at z = 0 (the reference paper's figure 5b), with the circle of
# the axisymmetric radius there and the tube wall (fig5b_circles.csv: x, y of the
# axisymmetric circle, then of the wall). capsule fills in TITLE, UNIT and CURVES (the plot
# clauses: the 3D points, then the circles it has), each between at signs.
set datafile separator ','
set title '@TITLE@: cross-profiles at z = 0'
set xlabel 'x / @UNIT@'
set ylabel 'y / @UNIT@'
set size ratio -1
set key outside right top
plot @CURVES@
