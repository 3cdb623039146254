set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'
set output '2d-study-cubic-rsph1-decomposition-boundary.svg.part'
$d0 << EOD
0.0625 0.00018346287515238552
0.03125 7.4030534233598651e-05
0.015625 2.3681707424257471e-05
0.0078125 6.5790565766677138e-06
0.00390625 1.7403128380002087e-06
EOD
$d1 << EOD
0.0625 0.00062263245506755105
0.03125 7.3158954139840304e-05
0.015625 0.00026305156694417242
0.0078125 0.00044857163954792334
0.00390625 0.00054595116480815609
EOD
$d2 << EOD
0.0625 0.00389286295762778
0.03125 0.0013407430829164182
0.015625 0.00040090032512027016
0.0078125 0.00010674923511502787
0.00390625 2.76962321020391e-05
EOD
$d3 << EOD
0.0625 0.04737376332188048
0.03125 0.056438788013190022
0.015625 0.061481278195535838
0.0078125 0.064134828823465773
0.00390625 0.065495071921406467
EOD
$d4 << EOD
0.0625 0.0018771394785455343
0.03125 0.00049417116059303264
0.015625 0.00015866177902296944
0.0078125 4.5669662719978585e-05
0.00390625 1.1956329945458357e-05
EOD
$d5 << EOD
0.0625 0.037290512783185181
0.03125 0.049102218184660762
0.015625 0.055455852380211224
0.0078125 0.058732527981290139
0.00390625 0.060394232628269706
EOD
set logscale xy
set format x '%g'
set format y '10^{%L}'
set key outside right top width -4
set grid
set title 'rsph1 cubic 2D at fixed h = 0.1, boundary particle' noenhanced
set xlabel 'dx' noenhanced
set ylabel '|error|' noenhanced
plot $d0 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation value' noenhanced, $d1 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing value' noenhanced, $d2 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation d_x' noenhanced, $d3 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing d_x' noenhanced, $d4 using 1:2 with linespoints pt 7 ps 0.6 title 'discretisation d_y' noenhanced, $d5 using 1:2 with linespoints dashtype 2 pt 6 ps 0.6 title 'smoothing d_y' noenhanced
unset output
