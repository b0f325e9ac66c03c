# scripts/teeth_figures.sh: transmission error of the motor-load mesh while the PID step turns the
# load (servo_pid_teeth.yaml, samples in contact only). Rerun with `gnuplot transmission_error.gp`.
set terminal pngcairo size 1000,800 font ",11" noenhanced
set output "transmission_error.png"
set multiplot layout 3,1
set xlabel "load gear angle (deg)"
set grid
set ylabel "TE (urad)"
plot "transmission_error.dat" using 1:2 with linespoints pt 7 ps 0.4 title "motor_load.transmission_error_rad: driving flank, then the braking flank"
set ylabel "TE -+ b/2 (urad)"
plot "transmission_error.dat" using 1:3 with linespoints pt 7 ps 0.4 title "the same, less the rigid flank's half play: the contact's own deflection"
set ylabel "tooth pairs"
set yrange [0.5:2.5]
set ytics 1
plot "transmission_error.dat" using 1:4 with steps title "motor_load.tooth_pairs (the mesh period: 360/40 = 9 deg)"
unset multiplot
