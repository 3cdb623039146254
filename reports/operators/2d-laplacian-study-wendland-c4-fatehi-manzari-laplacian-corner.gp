set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-fatehi-manzari-laplacian-corner.svg.part'
$d0 << EOD
0.10000000000000001 0.46324088293335158
0.050000000000000003 0.4954630695638178
0.025000000000000001 0.10122268023057365
0.012500000000000001 0.056513805719833977
EOD
$d1 << EOD
0.10000000000000001 0.45211044575867182
0.050000000000000003 0.22605522287933591
0.025000000000000001 0.11302761143966795
0.012500000000000001 0.056513805719833977
EOD
$d2 << EOD
0.025000000000000001 0.10122268023057228
0.012500000000000001 0.056513805719834727
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'fatehi-manzari laplacian wendland-c4 2D, corner: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit 0.841, expected 1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
