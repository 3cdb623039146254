set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-fatehi-manzari-laplacian-interior-perturbed.svg.part'
$d0 << EOD
0.10000000000000001 0.0197774489568447
0.050000000000000003 0.0081216691447494188
0.025000000000000001 0.003671939981930019
0.012500000000000001 0.001753790045557025
EOD
$d1 << EOD
0.10000000000000001 0.0140303203644562
0.050000000000000003 0.0070151601822281001
0.025000000000000001 0.0035075800911140501
0.012500000000000001 0.001753790045557025
EOD
$d2 << EOD
0.10000000000000001 0.019005151909196799
0.050000000000000003 0.0084866945571906386
0.025000000000000001 0.0037897084354372376
0.012500000000000001 0.0016922831296497609
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'fatehi-manzari laplacian wendland-c4 2D, interior-perturbed: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit 1.16, expected 1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
