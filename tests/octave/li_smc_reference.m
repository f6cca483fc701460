% NSMC and ASMC of Li et al., transcribed from the authors' models for this test:
% vRTHS_NSMC.slx and vRTHS_ASMC.slx (charts "Controller/Control law", "Bounded-Gain Forgeting
% Estimator" and "Matrices update"; the Phase lead, Kalman Filter, BLS estimator and command
% Transfer Fcn blocks), F2_controller.m lines 6-21 and Main_ANSMC.m lines 48-50 (theta0 = 10).
% Each transfer function is its own block (tf2ss), the covariance matrices are full 2x2 as the
% blocks hold them. Replays the calls recorded by rths_controller_trace with the same RK4 stages:
% returns per tick the command y_gc at the tick and the estimate alpha_hat (NSMC: fixed).
function [y, alpha] = li_smc_reference(calls, dt, adaptive)
  pkg load control
  d1 = 53354; d2 = 0.00010595; d3 = 0.021072;
  alpha_hat0 = [54290, 221.64];
  Para = [alpha_hat0, 0.1 * 54290, 0.36 * 221.64, 188, 188, 0.1, 1];
  Rx = 6.25e-14 / dt;
  Bx = [0; 1]; Cx = [1, 0];
  z1 = 1600; z2 = 2; theta0 = 10; k0 = 1e6;
  blocks = {ss(tf([2 * dt 1], [dt 1])), ss(tf([d3 1], [d1 * d2 d1])), ...
            ss(tf(z1, [1 z2 z1])), ss(tf([z1 0], [1 z2 z1]))};
  [Al, Bl, Cl, Dl] = ssdata(blocks{1}); [Ac, Bc, Cc, Dc] = ssdata(blocks{2});
  [Af, Bf, Cf, Df] = ssdata(blocks{3}); [Ad, Bd, Cd, Dd] = ssdata(blocks{4});
  % State: lead x, v, a (1 each), x_hat (2), Phi, command (1), F(u), F(x_m), sF(x_m) (2 each),
  % Psi_hat (2), P (4), Pi (4): 26 values.
  st = zeros(26, 1);
  if adaptive
    st(15:16) = alpha_hat0' - [z1; z2];
    st(17:20) = reshape(k0 * eye(2), 4, 1);
    st(21:24) = reshape(1e-10 * eye(2), 4, 1);
  end
  p = struct('adaptive', adaptive, 'Para', Para, 'alpha_hat0', alpha_hat0, 'Rx', Rx, 'Bx', Bx, 'Cx', Cx, ...
             'z1', z1, 'z2', z2, 'theta0', theta0, 'k0', k0, 'Al', Al, 'Bl', Bl, 'Cl', Cl, 'Dl', Dl, ...
             'Ac', Ac, 'Bc', Bc, 'Cc', Cc, 'Dc', Dc, 'Af', Af, 'Bf', Bf, 'Cf', Cf, 'Df', Df, ...
             'Ad', Ad, 'Bd', Bd, 'Cd', Cd, 'Dd', Dd);
  % Per tick: its update row (no discrete part here), then the RK4 stages' evaluations (only the
  % first at the last tick, which the loop evaluates for its command without stepping on).
  ticks = find(calls(:, 1) == 0);
  n = numel(ticks);
  y = zeros(n, 1); alpha = zeros(n, 2);
  for k = 1:n
    r = ticks(k);
    in = calls(r + 1:min(r + 4, rows(calls)), 3:6);
    [k1, y(k), al] = rates(st, in(1, :), p);
    alpha(k, :) = al';
    if k < n
      k2 = rates(st + dt / 2 * k1, in(2, :), p);
      k3 = rates(st + dt / 2 * k2, in(3, :), p);
      k4 = rates(st + dt * k3, in(4, :), p);
      st = st + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    end
  end
end

function [ds, y_gc, al] = rates(st, in, p)
  x_d = in(1); v_d = in(2); a_d = in(3); x_m = in(4);
  lead = [p.Cl * st(1) + p.Dl * x_d, p.Cl * st(2) + p.Dl * v_d, p.Cl * st(3) + p.Dl * a_d];
  xhat = st(4:5); Phi = st(6);
  if p.adaptive
    Psi = st(15:16); P = reshape(st(17:20), 2, 2); Pk = reshape(st(21:24), 2, 2);
    al = Psi + [p.z1; p.z2];
  else
    al = p.alpha_hat0';
  end
  % Controller/Control law, as the chart computes it.
  a_bar = p.Para(3:4); lambda = p.Para(5); lambda1 = p.Para(6); eta = p.Para(7);
  f = [xhat(1); xhat(2)];
  e0 = xhat(1) - lead(1); e1 = xhat(2) - lead(2);
  E = e1 + lambda * e0;
  h = lead(3) - lambda * e1;
  u_hat = al' * f + h;
  k0s = a_bar * abs(f);
  k = lambda1 * Phi;
  dPhi = eta + k0s - k;
  if abs(E) >= Phi
    sat = sign(E);
  else
    sat = E / Phi;
  end
  u = u_hat - k * sat;
  y_gc = p.Cc * st(7) + p.Dc * u;
  ds = zeros(26, 1);
  ds(1) = p.Al * st(1) + p.Bl * x_d; ds(2) = p.Al * st(2) + p.Bl * v_d; ds(3) = p.Al * st(3) + p.Bl * a_d;
  A = [0 1; -al'];
  if p.adaptive
    K = Pk * p.Cx' / p.Rx;
    ds(21:24) = reshape(A * Pk + Pk * A' - Pk * (p.Cx' * p.Cx) * Pk / p.Rx, 4, 1);
  else
    K = [0; 0];  % steady-state Kalman filter with Q = 0
  end
  ds(4:5) = A * xhat + p.Bx * u + K * (x_m - p.Cx * xhat);
  ds(6) = dPhi;
  ds(7) = p.Ac * st(7) + p.Bc * u;
  ds(8:9) = p.Af * st(8:9) + p.Bf * u;
  ds(10:11) = p.Af * st(10:11) + p.Bf * x_m;
  ds(12:13) = p.Ad * st(12:13) + p.Bd * x_m;
  if p.adaptive
    input = [p.z1 * x_m; p.Cf * st(10:11) + p.Df * x_m; p.Cd * st(12:13) + p.Dd * x_m; p.Cf * st(8:9) + p.Df * u];
    % Bounded-Gain Forgeting Estimator, as the chart computes it.
    yy = input(1) - input(4);
    W = -[input(2) input(3)];
    e1b = W * Psi - yy;
    ds(15:16) = -P * W' * e1b;
    theta = p.theta0 * (1 - norm(P) / p.k0);
    ds(17:20) = reshape(theta * P - P * (W' * W) * P, 4, 1);
  end
end
