% NSMC and ASMC of Li et al., transcribed from the authors' models for this test:
% vRTHS_NSMC.slx and vRTHS_ASMC.slx (charts "Controller/Control law", "Bounded-Gain Forgeting
% Estimator" and "Matrices update"; the Phase lead, Kalman Filter, BLS estimator and command
% Transfer Fcn blocks), F2_controller.m lines 6-21 and Main_ANSMC.m lines 48-50 (theta0 = 10).
% Each transfer function is its own block (tf2ss), the covariance matrices are full 2x2 as the
% blocks hold them. Replays the calls recorded by rths_controller_trace with the same RK4 stages:
% returns per tick the command y_gc at the tick and the estimate alpha_hat (NSMC: fixed).
% (One loop over the stages with the constants in local variables: Octave spends its time per
% statement, and this keeps the three ports' checks to about a minute each.)
function [y, alpha] = li_smc_reference(calls, dt, adaptive)
  pkg load control
  d1 = 53354; d2 = 0.00010595; d3 = 0.021072;
  alpha_hat0 = [54290, 221.64];
  a_bar = [0.1 * 54290, 0.36 * 221.64]; lambda = 188; lambda1 = 188; eta = 0.1;
  Rx = 6.25e-14 / dt;
  z1 = 1600; z2 = 2; theta0 = 10; k0 = 1e6;
  [Al, Bl, Cl, Dl] = ssdata(ss(tf([2 * dt 1], [dt 1])));        % Phase lead, one block per target
  [Ac, Bc, Cc, Dc] = ssdata(ss(tf([d3 1], [d1 * d2 d1])));       % the command's Transfer Fcn
  [Af, Bf, Cf, Df] = ssdata(ss(tf(z1, [1 z2 z1])));              % BLS: Transfer Fcn and Fcn2
  [Ad, Bd, Cd, Dd] = ssdata(ss(tf([z1 0], [1 z2 z1])));          % BLS: Transfer Fcn1
  % State: lead x, v, a (1 each), x_hat (2), Phi, command (1), F(u), F(x_m), sF(x_m) (2 each),
  % Psi_hat (2), P (4), Pi (4).
  st = zeros(25, 1);
  if adaptive
    st(14:15) = alpha_hat0' - [z1; z2];
    st(16:19) = reshape(k0 * eye(2), 4, 1);
    st(20:23) = reshape(1e-10 * eye(2), 4, 1);
  end
  ticks = find(calls(:, 1) == 0);
  n = numel(ticks);
  y = zeros(n, 1); alpha = zeros(n, 2);
  K = zeros(25, 4);
  weights = [0, dt / 2, dt / 2, dt];
  last_stage = 4;
  for k = 1:n
    r = ticks(k);
    if k == n
      last_stage = 1;  % the loop evaluates the last tick's command without stepping on
    end
    for s = 1:last_stage
      if s == 1
        x = st;
      else
        x = st + weights(s) * K(:, s - 1);
      end
      in = calls(r + s, 3:6);
      x_d = in(1); v_d = in(2); a_d = in(3); x_m = in(4);
      lead0 = Cl * x(1) + Dl * x_d; lead1 = Cl * x(2) + Dl * v_d; lead2 = Cl * x(3) + Dl * a_d;
      xhat = x(4:5); Phi = x(6);
      if adaptive
        al = x(14:15) + [z1; z2];
      else
        al = alpha_hat0';
      end
      % Controller/Control law, as the chart computes it.
      e0 = xhat(1) - lead0; e1 = xhat(2) - lead1;
      E = e1 + lambda * e0;
      h = lead2 - lambda * e1;
      u_hat = al' * xhat + h;
      k0s = a_bar * abs(xhat);
      kk = lambda1 * Phi;
      if abs(E) >= Phi
        sat = sign(E);
      else
        sat = E / Phi;
      end
      u = u_hat - kk * sat;
      if s == 1
        y(k) = Cc * x(7) + Dc * u;
        alpha(k, :) = al';
      end
      ds = zeros(25, 1);
      ds(1) = Al * x(1) + Bl * x_d; ds(2) = Al * x(2) + Bl * v_d; ds(3) = Al * x(3) + Bl * a_d;
      A = [0 1; -al'];
      if adaptive
        % The Kalman Filter block with A an input: time-varying, Pi' = A Pi + Pi A' - Pi C'C Pi/R.
        Pk = reshape(x(20:23), 2, 2);
        Kg = Pk(:, 1) / Rx;  % Pi C'/R with C = [1 0]
        ds(20:23) = reshape(A * Pk + Pk * A' - Pk(:, 1) * Pk(1, :) / Rx, 4, 1);
        ds(4:5) = A * xhat + [0; u] + Kg * (x_m - xhat(1));
        % The BLS filters and the Bounded-Gain Forgeting Estimator, as the chart computes it.
        ds(8:9) = Af * x(8:9) + Bf * u;
        ds(10:11) = Af * x(10:11) + Bf * x_m;
        ds(12:13) = Ad * x(12:13) + Bd * x_m;
        yy = z1 * x_m - (Cf * x(8:9) + Df * u);
        W = -[Cf * x(10:11) + Df * x_m, Cd * x(12:13) + Dd * x_m];
        P = reshape(x(16:19), 2, 2);
        PW = P * W';
        ds(14:15) = -PW * (W * x(14:15) - yy);
        theta = theta0 * (1 - norm(P) / k0);
        ds(16:19) = reshape(theta * P - PW * PW', 4, 1);
      else
        ds(4:5) = A * xhat + [0; u];  % steady-state Kalman filter with Q = 0: gain 0
      end
      ds(6) = eta + k0s - kk;
      ds(7) = Ac * x(7) + Bc * u;
      K(:, s) = ds;
    end
    if last_stage == 4
      st = st + dt / 6 * (K(:, 1) + 2 * K(:, 2) + 2 * K(:, 3) + K(:, 4));
    end
  end
end
