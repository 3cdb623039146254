set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-periodic-study-quintic-rsph2-laplacian-interior-perturbed.svg.part'
$d0 << EOD
0.033333333333333333 0.88650086243808734
0.016666666666666666 0.27072450047330665
0.0083333333333333332 0.10275458033780994
0.0041666666666666666 0.046187060963533678
0.0020833333333333333 0.022283909381087586
EOD
$d1 << EOD
0.033333333333333333 0.35654255009740138
0.016666666666666666 0.17827127504870069
0.0083333333333333332 0.089135637524350345
0.0041666666666666666 0.044567818762175172
0.0020833333333333333 0.022283909381087586
EOD
$d2 << EOD
0.016666666666666666 0.25371346974657982
0.0083333333333333332 0.11072726816838288
0.0041666666666666666 0.048324308237474856
0.0020833333333333333 0.021090006149878864
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'rsph2 laplacian quintic 2D, interior-perturbed: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit 1.2, expected 1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
