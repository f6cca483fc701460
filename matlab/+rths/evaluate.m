function Y = evaluate(X, varargin)
% RTHS.EVALUATE  N plants in parallel through the batched kernel: row i of Y is bit for bit
% rths.simulate of plant i.
%
%   Y = rths.evaluate(X, 'parameters', {'a3', 'ke'}, 'controller', 'smc', 'case', 2, ...
%                     'motion', 'kobe', 'outputs', {'J2', 'J4', 'force_margin'}, 'threads', 2)
%
% X: N x numel(parameters) doubles, one plant per row, in the parameters' units (the others
% nominal). outputs: 'J1'..'J9', 'force_margin', 'command_margin', 'status' (0 ok, 1 force limit,
% 2 diverged, 3 error); default {'J2', 'J4'}. threads: 0 = all the CPUs this process may use. Other options as
% rths.simulate (controller, case, motion, params, seed, fidelity, intensity, tracking_signal,
% plant_gain). Y: N x numel(outputs), NaN where a run has no such value.
  opts = rths.name_value(varargin, {'parameters', 'outputs', 'threads', 'controller', 'case', 'motion', 'params', ...
                               'seed', 'fidelity', 'intensity', 'tracking_signal', 'plant_gain'});
  Y = rths_mex('evaluate', X, opts);
end
