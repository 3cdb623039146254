set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-brookshaw-laplacian-interior-perturbed.svg.part'
$d0 << EOD
0.10000000000000001 1.8555069069240651
0.050000000000000003 3.7765465646305443
0.025000000000000001 7.9699821902571362
0.012500000000000001 16.698509802794259
EOD
$d1 << EOD
0.10000000000000001 2.0873137253492824
0.050000000000000003 4.1746274506985648
0.025000000000000001 8.3492549013971296
0.012500000000000001 16.698509802794259
EOD
$d2 << EOD
0.10000000000000001 1.8381118385944848
0.050000000000000003 3.8288885484647128
0.025000000000000001 7.9757864612712055
0.012500000000000001 16.614004004191841
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'brookshaw laplacian wendland-c4 2D, interior-perturbed: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -1.06, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
