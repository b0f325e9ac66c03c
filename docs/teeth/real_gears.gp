# scripts/real_gear_figures.sh: the play along the revolution and the loaded transmission error.
# Rerun with `gnuplot real_gears.gp` in docs/teeth.
set terminal pngcairo size 1000,420 font ",11" noenhanced
set grid
set output "play_along_revolution.png"
set xlabel "load gear angle (deg)"
set ylabel "play (deg)"
set xrange [0:360]
set xtics 45
set key bottom right
plot "play_along_revolution.dat" using 1:2 with lines lw 2 title "class 7 wheels: the play along the load gear's revolution, computed from both runouts and pitch deviations"
set terminal pngcairo size 1000,800 font ",11" noenhanced
set output "loaded_te.png"
set key top right
set multiplot layout 2,1
set xlabel "load gear roll (deg): one mesh period, 360/40 = 9 deg"
set xrange [0:9]
set xtics 1
set ylabel "deflection along the line of action (um)"
set y2label "tooth pairs"
set y2range [0:3]
set y2tics 1
set ytics nomirror
plot "loaded_te.dat" using 1:2 with lines lw 2 title "exact wheels: static TE under 0.2065 N m (c' b alone, 1.75 c' b in two)", \
     "" using 1:3 axes x1y2 with steps lw 1 title "tooth pairs in contact"
plot "loaded_te.dat" using 4:5 with lines lw 2 title "class 7 wheels: pitch deviations above the deflection leave one pair loaded", \
     "" using 4:6 axes x1y2 with steps lw 1 title "tooth pairs in contact"
unset multiplot
