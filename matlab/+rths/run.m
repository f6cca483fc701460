function s = run(study_file, varargin)
% RTHS.RUN  Runs a study file as `rths run` does: the same results file, resumable.
%
%   s = rths.run('studies/quickstart.toml', 'threads', 2)
%
% Options: threads (0 = all the CPUs this process may use), output (results file instead of the study's), overwrite,
% progress (true: log lines on stderr). s: runs, runs_already_done, runs_done_now, runs_not_ok,
% seconds, complete, output.
  opts = rths.name_value(varargin, {'threads', 'output', 'overwrite', 'progress'});
  s = rths_mex('run', study_file, opts);
end
