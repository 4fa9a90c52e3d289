# fig6: membrane tensions tau_1 (solid) and tau_2 (dashed) along the yz profile against
# theta / pi (the reference paper's figure 6). capsule fills in TITLE, SHADING (grey
# rectangles over the compression zones of the first run, or its wrinkled zones with the
# tension-field membrane), ZONES (what the grey is) and TENSIONS (the plot clauses), each
# between at signs.
set datafile separator ','
set title '@TITLE@: tensions along the yz profile (grey: @ZONES@)'
set xlabel '{/Symbol q} / {/Symbol p}'
set ylabel 'tension / G_s'
set size noratio
set xrange [0:1]
set key outside right top
set xzeroaxis lt 1 lc rgb 'gray40'
@SHADING@
plot @TENSIONS@
