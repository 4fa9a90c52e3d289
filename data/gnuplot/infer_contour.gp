# infer_contour: the measured contour over the profile capsule infer fitted, in the capsule's
# frame (z from its centre of mass, which the fit placed in the image), with the channel's
# walls at y = +-1. From profile.csv (y, z: both halves of the fitted profile) and
# contour.csv (y, z: the measured points, shifted by the fitted centre). capsule fills in
# TITLE between at signs.
set datafile separator ','
set title '@TITLE@' noenhanced
set size ratio -1
set xlabel 'z / ell (flow to the right)'
set ylabel 'y / ell'
set yrange [-1.1:1.1]
set grid
set key outside right top
plot 1 with lines lc rgb 'black' lw 2 notitle, -1 with lines lc rgb 'black' lw 2 notitle, \
     'profile.csv' every ::1 using 2:1 with lines lw 2 lc rgb '#1f77b4' title 'fitted profile', \
     'contour.csv' every ::1 using 2:1 with points pt 7 ps 0.5 lc rgb '#d62728' title 'measured'
