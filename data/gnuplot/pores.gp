# pores: the same capsule (a / ell, Ca) in the circular and the square pore, 3D model (the
# reference paper's figures 7-10): (a) yz profiles, (b) z = 0 cross-profiles with both walls
# (pores_walls.csv: x, y of the circle r = 1, then of the square's rounded outline), (c) the
# principal tensions along the profile. capsule fills in TITLE, each between at signs.
set datafile separator ','
set multiplot layout 1,3 title '@TITLE@'
set key top left
set size ratio -1
set xlabel 'z / ell'
set ylabel 'y / ell'
set yrange [-1.05:1.05]
# Both halves of the yz profile (y -> -y), and the walls y = +-1 of both pores.
plot 'circle/profile.csv' skip 1 using 3:2 with lines lw 2 lc rgb '#1f4e9c' title 'circle', \
     '' skip 1 using 3:(-$2) with lines lw 2 lc rgb '#1f4e9c' notitle, \
     'square/profile.csv' skip 1 using 3:2 with lines lw 2 dt 2 lc rgb '#c0392b' title 'square', \
     '' skip 1 using 3:(-$2) with lines lw 2 dt 2 lc rgb '#c0392b' notitle, \
     1 with lines lw 1 lc rgb '#777777' notitle, -1 with lines lw 1 lc rgb '#777777' notitle
set autoscale y
set xlabel 'x / ell'
set ylabel 'y / ell'
plot 'circle/cross_section.csv' skip 1 using 1:2 with lines lw 2 lc rgb '#1f4e9c' title 'circle', \
     'square/cross_section.csv' skip 1 using 1:2 with lines lw 2 dt 2 lc rgb '#c0392b' title 'square', \
     'pores_walls.csv' skip 1 using 1:2 with lines lw 1 lc rgb '#777777' title 'walls'
set size noratio
set xlabel '{/Symbol q} / {/Symbol p}'
set ylabel 'tension / G_s'
plot 'circle/profile.csv' skip 1 using 1:4 with lines lw 2 lc rgb '#1f4e9c' title '{/Symbol t}_1 circle', \
     'square/profile.csv' skip 1 using 1:4 with lines lw 2 dt 2 lc rgb '#c0392b' title '{/Symbol t}_1 square', \
     'circle/profile.csv' skip 1 using 1:5 with lines lw 1 lc rgb '#1f4e9c' title '{/Symbol t}_2 circle', \
     'square/profile.csv' skip 1 using 1:5 with lines lw 1 dt 2 lc rgb '#c0392b' title '{/Symbol t}_2 square'
unset multiplot
