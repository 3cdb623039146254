set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-laplacian-study-wendland-c4-brookshaw-laplacian-corner.svg.part'
$d0 << EOD
0.10000000000000001 12.546017503116008
0.050000000000000003 24.258927473924889
0.025000000000000001 47.710725708016504
0.012500000000000001 99.86384135734923
EOD
$d1 << EOD
0.10000000000000001 12.482980169668654
0.050000000000000003 24.965960339337308
0.025000000000000001 49.931920678674615
0.012500000000000001 99.86384135734923
EOD
$d2 << EOD
0.10000000000000001 12.327718519975313
0.050000000000000003 24.576943196783745
0.025000000000000001 48.99739849828633
0.012500000000000001 97.68281760581371
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'brookshaw laplacian wendland-c4 2D, corner: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -0.995, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
