set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-morris-laplacian-interior-perturbed.svg.part'
$d0 << EOD
0.10000000000000001 1.7782405751531876
0.050000000000000003 3.6053354567606668
0.025000000000000001 7.6240757653756983
0.012500000000000001 15.977812606864619
EOD
$d1 << EOD
0.10000000000000001 1.9972265758580774
0.050000000000000003 3.9944531517161548
0.025000000000000001 7.9889063034323096
0.012500000000000001 15.977812606864619
EOD
$d2 << EOD
0.10000000000000001 1.7590852557216756
0.050000000000000003 3.6632712972921575
0.025000000000000001 7.6287130222458206
0.012500000000000001 15.886691880779239
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'morris laplacian wendland-c4 2D, interior-perturbed: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -1.06, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
