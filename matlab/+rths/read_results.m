function T = read_results(results_file)
% RTHS.READ_RESULTS  Every run of a results file, one row per run: the columns of `rths export`
% (sample, controller, case, motion, the study's plant parameters, J1..J9, status,
% force_margin, peak_command, command_margin, stability_margin, delay_margin_ms, margin_basis,
% delay_tolerance_ms, delay_tolerance_capped), every double as stored.
%
%   T = rths.read_results('results/quickstart.h5')
%
% A table in MATLAB; in GNU Octave, which has no tables, a struct of columns (numbers as double
% column vectors, labels as cell arrays of character vectors).
  columns = rths_mex('read_results', results_file);
  if exist('struct2table', 'file') == 2 || exist('struct2table', 'builtin') == 5
    T = struct2table(columns);
  else
    T = columns;
  end
end
