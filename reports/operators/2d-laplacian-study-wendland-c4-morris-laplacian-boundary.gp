set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-morris-laplacian-boundary.svg.part'
$d0 << EOD
0.10000000000000001 9.0148584003232326
0.050000000000000003 17.179774284117329
0.025000000000000001 33.200580305931332
0.012500000000000001 66.572408844253687
EOD
$d1 << EOD
0.10000000000000001 8.3215511055317108
0.050000000000000003 16.643102211063422
0.025000000000000001 33.286204422126843
0.012500000000000001 66.572408844253687
EOD
$d2 << EOD
0.10000000000000001 8.9111536331790351
0.050000000000000003 17.339930880253803
0.025000000000000001 33.741220868696288
0.012500000000000001 65.655970232649622
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'morris laplacian wendland-c4 2D, boundary: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -0.96, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
