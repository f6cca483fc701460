% AMB of Galmez and Fermandois, transcribed from the authors' model for this test: the block
% diagram of AMB_L_8_vRTHS_simulation.slx (Controller subsystem: FIR "Derivatives" on x_t, two
% discrete Butterworth filters, the Dot Product, the "Gradient Adaptive Law" chart and its
% integrator with a [0, inf) saturation) and the parameters of AMB_L_1_vRTHS.m lines 45-86,
% with the benchmark's nominal plant in place of the authors' rounded one.
% Replays the calls recorded by rths_controller_trace: returns per tick the command x_c before
% the D/A converter and the saturated coefficients a.
function [x_c, a] = amb_reference(calls, dt)
  pkg load signal control
  % Initial model: the load system without specimen, as AMB_L_1_vRTHS.m builds it.
  gain = 1; a1_b0 = 2.1283e13; a2 = 4.2297e6; a3 = 3.3; b1 = 425; b2 = 9.9976e4;
  s = tf('s');
  Gest = tf(1, [0 0 1]);
  Ga = tf(1, [1 a3]);
  Gs = tf(a1_b0, [1 b1 b2]);
  G0 = feedback(Ga * Gest, a2 * s, -1);
  Gp = gain * feedback(Gs * G0, 1, -1);
  [num, den] = tfdata(Gp, 'v');
  num = num(end); den = den(end - 3:end);
  theta = flip(den / num)';
  % Backward differences and the noise filter.
  D = [1 0 0 0; [1 -1 0 0] / dt; [1 -2 1 0] / dt^2; [1 -3 3 -1] / dt^3];
  [bf, af] = butter(4, 20 / (1 / dt / 2));
  gam = diag(10 .^ [8.4 6.2 2.1 0.8]);
  g = diag(gam);
  w = [0, dt / 2, dt / 2, dt];
  updates = find(calls(:, 1) == 0);
  n = numel(updates);
  x_c = zeros(n, 1); a = zeros(n, 4);
  ht = zeros(4, 1); hm = zeros(4, 1); zm = zeros(4, 1); zc = zeros(4, 1);
  K = zeros(4, 4);
  % (Written out without function calls: Octave spends its time per call and statement.)
  for k = 1:n
    r = updates(k);
    ht = [calls(r, 3); ht(1:3)];
    [fm, zm] = filter(bf, af, calls(r, 6), zm);
    hm = [fm; hm(1:3)];
    % Each FIR output and dot product summed term by term from the first, as the blocks do.
    phi_t = [D(1, 1) * ht(1) + D(1, 2) * ht(2) + D(1, 3) * ht(3) + D(1, 4) * ht(4);
             D(2, 1) * ht(1) + D(2, 2) * ht(2) + D(2, 3) * ht(3) + D(2, 4) * ht(4);
             D(3, 1) * ht(1) + D(3, 2) * ht(2) + D(3, 3) * ht(3) + D(3, 4) * ht(4);
             D(4, 1) * ht(1) + D(4, 2) * ht(2) + D(4, 3) * ht(3) + D(4, 4) * ht(4)];
    phi_m = [D(1, 1) * hm(1) + D(1, 2) * hm(2) + D(1, 3) * hm(3) + D(1, 4) * hm(4);
             D(2, 1) * hm(1) + D(2, 2) * hm(2) + D(2, 3) * hm(3) + D(2, 4) * hm(4);
             D(3, 1) * hm(1) + D(3, 2) * hm(2) + D(3, 3) * hm(3) + D(3, 4) * hm(4);
             D(4, 1) * hm(1) + D(4, 2) * hm(2) + D(4, 3) * hm(3) + D(4, 4) * hm(4)];
    amb = max(theta, 0);
    x_c(k) = amb(1) * phi_t(1) + amb(2) * phi_t(2) + amb(3) * phi_t(3) + amb(4) * phi_t(4);
    a(k, :) = amb';
    [bxc, zc] = filter(bf, af, x_c(k), zc);
    % The chart A_ambp = adaptivegain*error*x_m with error = (x_c - amb_a'*x_m)/(1 + x_m'*x_m),
    % integrated by RK4 over the step with the discrete signals held.
    den = 1 + (phi_m(1) * phi_m(1) + phi_m(2) * phi_m(2) + phi_m(3) * phi_m(3) + phi_m(4) * phi_m(4));
    th = theta;
    for s = 1:4
      if s > 1
        th = theta + w(s) * K(:, s - 1);
      end
      am = max(th, 0);
      e = (bxc - (am(1) * phi_m(1) + am(2) * phi_m(2) + am(3) * phi_m(3) + am(4) * phi_m(4))) / den;
      K(:, s) = g .* e .* phi_m;
    end
    theta = theta + dt / 6 * (K(:, 1) + 2 * K(:, 2) + 2 * K(:, 3) + K(:, 4));
  end
end
