set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-study-cubic-rsph1-decomposition-interior.svg.part'
$d0 << EOD
0.0625 3.035371040992392e-06
0.03125 3.7763609478554117e-07
0.015625 8.6439841870660644e-09
0.0078125 1.5159319167795324e-09
0.00390625 7.5455439747969255e-11
EOD
$d1 << EOD
0.0625 0.0066845137073128225
0.03125 0.0066845137073128225
0.015625 0.0066845137073128225
0.0078125 0.0066845137073128225
0.00390625 0.0066845137073128225
EOD
$d2 << EOD
0.0625 4.4092654105985871e-05
0.03125 3.447795888112423e-06
0.015625 1.8250098396768201e-07
0.0078125 6.3806764840279237e-09
0.00390625 2.5159957856815858e-09
EOD
$d3 << EOD
0.0625 0.0037254745366757103
0.03125 0.0037254745366757103
0.015625 0.0037254745366757103
0.0078125 0.0037254745366757103
0.00390625 0.0037254745366757103
EOD
$d4 << EOD
0.0625 7.5636636177168039e-08
0.03125 6.9777967379240061e-06
0.015625 2.1450474532442969e-07
0.0078125 7.6275228602553768e-09
0.00390625 5.3602825740898218e-09
EOD
$d5 << EOD
0.0625 0.010203509976870972
0.03125 0.010203509976870972
0.015625 0.010203509976870972
0.0078125 0.010203509976870972
0.00390625 0.010203509976870972
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'rsph1 cubic 2D at fixed h = 0.1, interior particle' noenhanced
set xlabel 'dx' noenhanced
set ylabel '|error|' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation value' noenhanced, $d1 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing value' noenhanced, $d2 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation d_x' noenhanced, $d3 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing d_x' noenhanced, $d4 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation d_y' noenhanced, $d5 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing d_y' noenhanced
unset output
