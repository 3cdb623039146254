set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-fatehi-manzari-laplacian-boundary.svg.part'
$d0 << EOD
0.10000000000000001 0.47228760404439718
0.050000000000000003 0.38735990818126059
0.025000000000000001 1.0329565722694372
0.012500000000000001 0.06696376191989864
EOD
$d1 << EOD
0.10000000000000001 0.53571009535918912
0.050000000000000003 0.26785504767959456
0.025000000000000001 0.13392752383979728
0.012500000000000001 0.06696376191989864
EOD
$d2 << EOD
0.025000000000000001 1.0329565722693754
0.012500000000000001 0.066963761919902512
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'fatehi-manzari laplacian wendland-c4 2D, boundary: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit 3.95, expected 1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
