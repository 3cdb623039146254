set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-brookshaw-laplacian-boundary.svg.part'
$d0 << EOD
0.10000000000000001 9.160242373460731
0.050000000000000003 17.496768068790029
0.025000000000000001 33.822747307379238
0.012500000000000001 67.869520107874479
EOD
$d1 << EOD
0.10000000000000001 8.4836900134843098
0.050000000000000003 16.96738002696862
0.025000000000000001 33.934760053937239
0.012500000000000001 67.869520107874479
EOD
$d2 << EOD
0.10000000000000001 9.0594940036837848
0.050000000000000003 17.646532914186874
0.025000000000000001 34.372794304500751
0.012500000000000001 66.953037973236306
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'brookshaw laplacian wendland-c4 2D, boundary: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -0.962, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
