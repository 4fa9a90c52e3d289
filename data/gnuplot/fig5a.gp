# fig5a: capsule profiles in the yz-plane (the reference paper's figure 5a), the
# axisymmetric meridian as a line and the 3D cut through the P2 elements as points,
# each mirrored about the axis. capsule fills in TITLE (a / R and Ca), UNIT (the length
# unit), PORE (1: draw the tube wall), SHADING (grey rectangles over the compression zones,
# tau_2 < 0, of the first run, or its wrinkled zones with the tension-field membrane), ZONES
# (what the grey is) and PROFILES (one plot clause per run), each between at signs.
set datafile separator ','
set title '@TITLE@: profiles in the yz-plane'.(@PORE@ ? ' (grey: @ZONES@)' : '')
set xlabel 'z / @UNIT@'
set ylabel 'y / @UNIT@'
set size ratio -1
set key outside right top
@SHADING@
if (@PORE@) {
  set yrange [-1.15:1.15]
  set arrow 100 from graph 0, first 1 to graph 1, first 1 nohead lw 3 lc rgb 'black'
  set arrow 101 from graph 0, first -1 to graph 1, first -1 nohead lw 3 lc rgb 'black'
}
plot @PROFILES@
