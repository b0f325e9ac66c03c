% Independent cross-check of `gearsim analyze --json` with GNU Octave's control package.
%
% Octave builds every model from the parameters of docs/model.md on its own (nothing is taken from gearsim
% but the numbers to check) and computes tf, poles, ranks, place and margin; each must agree with
% gearsim to 1e-6 relative. Usage (from the source folder):
%   octave --no-gui --quiet tests/octave/cross_check.m path/to/gearsim
% Exits 1 when any quantity disagrees.

1;  % a script file, not a function file

function a = gearsim_json(gearsim, scene)
  [status, text] = system(sprintf('"%s" analyze %s --json', gearsim, scene));
  if status != 0
    error('gearsim analyze %s failed: %s', scene, text);
  end
  a = jsondecode(text);
end

function failures = check(failures, name, got, expected)
  got = got(:);
  expected = expected(:);
  scale = max(abs(expected), 1e-9 * max(abs(expected)) + eps);
  if numel(got) != numel(expected)
    printf('FAIL %-52s sizes %d vs %d\n', name, numel(got), numel(expected));
    failures += 1;
    return;
  end
  worst = max(abs(got - expected) ./ max(scale, 1e-12));
  ok = worst <= 1e-6;
  printf('%s %-52s worst relative difference %.2e\n', ifelse_text(ok), name, worst);
  failures += !ok;
end

function t = ifelse_text(ok)
  if ok
    t = 'ok  ';
  else
    t = 'FAIL';
  end
end

% gearsim's {re, im} lists as complex column vectors.
function z = complexes(list)
  z = arrayfun(@(p) complex(p.re, p.im), list(:));
end

% Each expected root matched to the nearest reported one (relative to its size, or to 1).
function failures = check_roots(failures, name, reported, expected)
  got = zeros(size(expected));
  for k = 1:numel(expected)
    [~, i] = min(abs(reported - expected(k)));
    got(k) = reported(i);
  end
  failures = check(failures, name, [real(got); imag(got)], [real(expected); imag(expected)]);
  if numel(reported) != numel(expected)
    printf('FAIL %-52s %d poles vs %d\n', name, numel(reported), numel(expected));
    failures += 1;
  end
end

% The value after `key:` in a scene file (the scene's own gains, read as text).
function v = scene_number(file, key)
  text = fileread(file);
  token = regexp(text, ['\n\s*' key ':\s*([-+0-9.eE]+)'], 'tokens', 'once');
  v = str2double(token{1});
end

pkg load control
args = argv();
gearsim = args{1};
failures = 0;

%% Servo (docs/model.md, section 1): theta_l / V and x = [theta_l, w_l].
N = 14; k = 7.67e-3; R = 2.6; Jm = 3.87e-7; Jl = 3.42e-5; KT = 1.6277;
Jeq = Jm * N^2 + Jl;
A = [0 1; 0 -(N * k)^2 / (R * Jeq)];
B = [0; N * k / (R * Jeq)];
P = tf(N * k, [R * Jeq, (N * k)^2, 0]);
s = gearsim_json(gearsim, 'scenes/servo_pid.yaml');
failures = check(failures, 'servo A', s.plant.A, A);
failures = check(failures, 'servo B', s.plant.B, B);
failures = check(failures, 'servo C', s.plant.C, [KT 0]);
[num, den] = tfdata(P, 'v');
failures = check(failures, 'servo tf (monic)', [s.plant.tf_rad_per_V.num(:); ...
                 s.plant.tf_rad_per_V.den(:)] / s.plant.tf_rad_per_V.den(1), ...
                 [num(end); den(:)] / den(1));
failures = check_roots(failures, 'servo open-loop poles', complexes(s.open_loop_poles), pole(P));
failures = check(failures, 'servo reachability rank', s.reachability_rank, rank(ctrb(A, B)));
failures = check(failures, 'servo observability rank', s.observability_rank.potentiometer, ...
                 rank(obsv(A, [KT 0])));
% The scene's PID kp + ki/s + kd s/(1 + tau s) on P: margin and closed-loop poles.
scene = 'scenes/servo_pid.yaml';
kp = scene_number(scene, 'kp'); ki = scene_number(scene, 'ki'); kd = scene_number(scene, 'kd');
tau = scene_number(scene, 'derivative_filter_s');
C = kp + tf(ki, [1 0]) + tf([kd 0], [tau 1]);
L = C * P;
[~, pm, ~, wp] = margin(L);
failures = check(failures, 'servo PID phase margin (deg)', ...
                 s.loop.gain_crossovers(1).phase_margin_deg, pm);
failures = check(failures, 'servo PID gain crossover (rad/s)', ...
                 s.loop.gain_crossovers(1).frequency_rad_s, wp);
failures = check_roots(failures, 'servo PID closed-loop poles', ...
                       complexes(s.loop.closed_loop_poles), pole(feedback(L, 1)));

% State feedback with feedforward and integral (docs/model.md, section 3): place.
sigma = 3 / 0.15; xi = 0.6; wd = sigma * sqrt(1 - xi^2) / xi;
f = gearsim_json(gearsim, 'scenes/servo_feedforward.yaml');
K = place(A, B, [-sigma + 1i * wd, -sigma - 1i * wd]);
failures = check(failures, 'feedforward K (place)', f.state_feedback.K, K);
Cy = [1 0];
failures = check(failures, 'feedforward Nbar', f.state_feedback.Nbar, ...
                 1 / (-Cy * ((A - B * K) \ B)));
g = gearsim_json(gearsim, 'scenes/servo_integral.yaml');
Aa = [0 Cy; zeros(2, 1) A]; Ba = [0; B];
% (place warns that this gain is large against ||A|| / ||B||: advice, not an error.)
warning('off', 'all');
Ka = place(Aa, Ba, [-2 * sigma + 1i * wd, -2 * sigma - 1i * wd, -3 * sigma]);
warning('on', 'all');
failures = check(failures, 'integral [K_I, K] (place)', [g.state_feedback.K_I; ...
                 g.state_feedback.K(:)], Ka);

%% Maglev (docs/model.md, section 2): x = [h - h_eq, h', i - i_eq].
m = 0.2; Lc = 0.5; Rc = 50; Km = 19.62; b = 0.1; grav = 9.81; V = 5;
h_eq = (V / Rc) * sqrt(Km / (m * grav)); i_eq = V / Rc;
Am = [0 1 0; 2 * grav / h_eq, -b / m, -2 * grav / i_eq; 0 0 -Rc / Lc];
Bm = [0; 0; 1 / Lc];
Ph = tf(ss(Am, Bm, [1 0 0], 0));
q = gearsim_json(gearsim, 'scenes/maglev_cascade.yaml');
failures = check(failures, 'maglev h_eq (m)', q.operating_point.gap_m, h_eq);
failures = check(failures, 'maglev A', q.plant.A, Am);
failures = check(failures, 'maglev B', q.plant.B, Bm);
[num, den] = tfdata(Ph, 'v');
failures = check(failures, 'maglev tf (monic)', [q.plant.tf.num(:); q.plant.tf.den(:)] / ...
                 q.plant.tf.den(1), [num(end); den(:)] / den(1));
failures = check_roots(failures, 'maglev open-loop poles', complexes(q.open_loop_poles), eig(Am));
failures = check(failures, 'maglev reachability rank', q.reachability_rank, rank(ctrb(Am, Bm)));
failures = check(failures, 'maglev observability rank (h)', q.observability_rank.h, ...
                 rank(obsv(Am, [1 0 0])));
failures = check(failures, 'maglev observability rank (i)', q.observability_rank.i, ...
                 rank(obsv(Am, [0 0 1])));
% Inner lead network C1 and outer C2 (docs/model.md) in cascade.
C1 = -20 * tf([0.05 1], [0.002 1]);
C2 = 4200 * tf(conv([1/60 1], [1/60 1]), conv([1 0], conv([1/3300 1], [1/3300 1])));
L1 = C1 * Ph;
[gm, pm, wg, wp] = margin(L1);
failures = check(failures, 'maglev inner phase margin (deg)', ...
                 q.inner_loop.gain_crossovers(1).phase_margin_deg, pm);
failures = check(failures, 'maglev inner gain crossover (rad/s)', ...
                 q.inner_loop.gain_crossovers(1).frequency_rad_s, wp);
failures = check(failures, 'maglev inner gain margin', q.inner_loop.phase_crossovers(1).gain_margin, gm);
failures = check(failures, 'maglev inner phase crossover (rad/s)', ...
                 q.inner_loop.phase_crossovers(1).frequency_rad_s, wg);
% The whole loop seen by y: L = C1 (1 + C2) P; closed-loop poles from den + num.
[n, d] = tfdata(C1 * (1 + C2) * Ph, 'v');
failures = check_roots(failures, 'maglev cascade closed-loop poles', ...
                       complexes(q.cascade.closed_loop_poles), roots(d + [zeros(1, numel(d) - numel(n)) n]));

if failures > 0
  printf('%d quantities disagree with Octave\n', failures);
  exit(1);
end
printf('all quantities agree with Octave to 1e-6 relative\n');
