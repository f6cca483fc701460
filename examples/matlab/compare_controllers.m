% COMPARE_CONTROLLERS  PI-P against SMC on the benchmark's uncertain plants, from MATLAB or Octave.
%
%   addpath('matlab', 'build/matlab'); addpath('examples/matlab');
%   compare_controllers()                    % El Centro, 16 perturbed plants
%   compare_controllers('quake.csv', 8)      % another motion and size
%
% Writes and runs a study (PI-P and SMC, cases 1-4), reads every run back with rths.read_results,
% and prints the mean J4 of the ok runs per controller and case: the means `rths summary` prints
% (CI checks them against it).
function means = compare_controllers(motion, samples, work_dir)
  if nargin < 1, motion = 'el-centro'; end
  if nargin < 2, samples = 16; end
  if nargin < 3, work_dir = tempname(); mkdir(work_dir); end
  study = fullfile(work_dir, 'compare.toml');
  out = fullfile(work_dir, 'compare.h5');
  f = fopen(study, 'w');
  fprintf(f, 'name = "compare"\nseed = 5\nsamples = %d\ncases = [1, 2, 3, 4]\nmotions = ["%s"]\noutput = "%s"\n', ...
          samples, motion, out);
  fprintf(f, '[controllers.PI-P]\ntype = "pi-p"\n[controllers.SMC]\ntype = "smc"\n');
  fclose(f);
  rths.run(study, 'threads', 0, 'overwrite', true);
  T = rths.read_results(out);
  controllers = {'PI-P', 'SMC'};
  cases = {'1', '2', '3', '4'};
  means = zeros(numel(controllers), numel(cases));
  for i = 1:numel(controllers)
    for k = 1:numel(cases)
      ok = strcmp(T.controller, controllers{i}) & strcmp(T.case, cases{k}) & strcmp(T.status, 'ok');
      means(i, k) = mean(T.J4(ok));
    end
  end
  fprintf('mean J4 (%%) over the ok runs\n%-6s %10s %10s %10s %10s\n', '', 'case 1', 'case 2', 'case 3', 'case 4');
  for i = 1:numel(controllers)
    fprintf('%-6s %10.4f %10.4f %10.4f %10.4f\n', controllers{i}, means(i, :));
  end
end
