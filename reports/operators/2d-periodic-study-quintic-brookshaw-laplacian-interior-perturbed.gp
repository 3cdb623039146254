set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-periodic-study-quintic-brookshaw-laplacian-interior-perturbed.svg.part'
$d0 << EOD
0.033333333333333333 15.715512480975207
0.016666666666666666 31.583246583961714
0.0083333333333333332 64.391554735258381
0.0041666666666666666 127.20096816729551
0.0020833333333333333 252.30773441071338
EOD
$d1 << EOD
0.033333333333333333 15.769233400669586
0.016666666666666666 31.538466801339172
0.0083333333333333332 63.076933602678345
0.0041666666666666666 126.15386720535669
0.0020833333333333333 252.30773441071338
EOD
$d2 << EOD
0.033333333333333333 15.81100611453336
0.016666666666666666 31.665275755098335
0.0083333333333333332 63.417196943890495
0.0041666666666666666 127.00792184235644
0.0020833333333333333 254.36337441697913
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'brookshaw laplacian quintic 2D, interior-perturbed: L2 error' noenhanced
set xlabel 'h' noenhanced
set ylabel 'L2 error' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'lap (fit -1, expected -1)' noenhanced, $d1 using 1:2 with lines dashtype 2 lc rgb 'gray' notitle, $d2 using 1:2 with lines dashtype 3 lw 2 lc rgb 'black' notitle
unset output
