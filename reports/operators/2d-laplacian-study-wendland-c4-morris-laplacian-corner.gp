set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-morris-laplacian-corner.svg.part'
$d0 << EOD
0.10000000000000001 12.336833178574484
0.050000000000000003 23.846459571753503
0.025000000000000001 46.843320705742499
0.012500000000000001 97.909207283959518
EOD
$d1 << EOD
0.10000000000000001 12.23865091049494
0.050000000000000003 24.477301820989879
0.025000000000000001 48.954603641979759
0.012500000000000001 97.909207283959518
EOD
$d2 << EOD
0.10000000000000001 12.125850482372645
0.050000000000000003 24.150189229528348
0.025000000000000001 48.098204795603507
0.012500000000000001 95.793754764090366
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'morris laplacian wendland-c4 2D, corner: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -0.994, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
