set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output 'fig8-neighbours.svg.part'
$d0 << EOD
17.850000000000001 4
19.550000000000001 4
21.25 4
22.949999999999999 4
24.649999999999999 4
26.350000000000001 44
28.049999999999997 4
29.75 72
31.449999999999999 40
33.149999999999999 4
34.849999999999994 66
36.549999999999997 6
38.25 40
39.950000000000003 0
41.649999999999999 0
43.349999999999994 46
45.049999999999997 0
46.75 594
48.450000000000003 72
50.149999999999999 99
EOD
set style fill solid 0.6
set key off
set grid ytics
set boxwidth 1.53
set title 'Fig. 8 layout, h = 0.5625: neighbours per particle' noenhanced
set xlabel 'n_neighbors' noenhanced
set ylabel 'particles'
plot $d0 using 1:2 with boxes
unset output
