function r = simulate(varargin)
% RTHS.SIMULATE  One virtual RTHS run, as `rths simulate` runs it (the same bits).
%
%   r = rths.simulate('controller', 'smc', 'case', 2, 'motion', 'kobe', 'plant', struct('a3', 2.1))
%
% Options: controller ('pi-p', 'smc', or a struct: struct('plugin', 'lib.so', ...) or
% struct('study', 'study.toml', 'label', 'PI-P')), case (1..4 or a case file), motion
% ('el-centro', 'kobe', 'morgan-hill', 'chirp' or a file), plant (struct of plant parameters,
% the others nominal), params (struct of controller parameters), seed (sensor noise), history
% (true: r.history holds the time histories as column vectors), fidelity ('exact' or
% 'simulink'), intensity, tracking_signal, plant_gain, delay_tolerance (true: also the largest
% added command delay with which the run finishes ok, by simulation; about 8 more runs).
%
% r: J1..J9 (J1 in ms, the others in %; NaN when the run did not finish), status ('ok',
% 'force_limit', 'diverged', 'error'), message, force_margin, command_margin, stability_margin (1/s),
% delay_margin_ms (docs/model.md §13), margin_basis ('exact', 'linearised', 'non-smooth',
% 'frozen', 'non-smooth+frozen'), delay_tolerance_ms (NaN unless asked), delay_tolerance_capped,
% peak_force_N, ticks, plant. Bad input: error 'rths:input' with the engine's message.
  opts = rths.name_value(varargin, {'controller', 'case', 'motion', 'plant', 'params', 'seed', 'history', ...
                               'fidelity', 'intensity', 'tracking_signal', 'plant_gain', 'delay_tolerance'});
  r = rths_mex('simulate', opts);
end
