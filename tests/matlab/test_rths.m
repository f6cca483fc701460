function test_rths(rths_exe, work_dir)
% TEST_RTHS  The MEX interface under octave-cli (ctest): the bits of the command line, evaluate
% rows equal to simulate, the checks and messages of bad input, a study run and its results
% against `rths summary`. Any failure is an error (octave-cli then exits non-zero).
  more off;

  % simulate: J1..J9 bit for bit those of `rths simulate`.
  r = rths.simulate('controller', 'smc', 'case', 2, 'motion', 'kobe', 'plant', struct('a3', 2.1), ...
                    'params', struct('lambda', 150), 'seed', 3);
  [status, json] = system([rths_exe ' simulate --controller smc --case 2 --motion kobe --a3 2.1 ' ...
                           '--param lambda=150 --seed 3 --format json']);
  assert(status == 0, 'rths simulate failed');
  for j = 1:9
    token = regexp(json, sprintf('"J%d": ([-0-9.eE+]+)', j), 'tokens', 'once');
    assert(~isempty(token), sprintf('J%d not in the CLI output', j));
    assert(r.(sprintf('J%d', j)) == str2double(token{1}), sprintf('J%d differs from rths simulate', j));
  end
  assert(strcmp(r.status, 'ok'));
  assert(r.plant.a3 == 2.1);
  assert(~isfield(r, 'history'));

  % A short motion for the rest: the first 8 s of El Centro.
  data = fullfile(fileparts(mfilename('fullpath')), '..', '..', 'data', 'benchmark', 'el_centro_1940.csv');
  lines = strsplit(fileread(data), "\n");
  quake = fullfile(work_dir, 'quake8.csv');
  f = fopen(quake, 'w');
  fprintf(f, '%s\n', lines{1});
  for i = 2:numel(lines)
    if isempty(lines{i}), continue; end
    t = sscanf(lines{i}, '%f,', 1);
    if t <= 8.0, fprintf(f, '%s\n', lines{i}); end
  end
  fclose(f);

  % delay_tolerance: asked for, the command line's value; not asked for, NaN.
  d = rths.simulate('controller', 'smc', 'case', 3, 'motion', quake, 'delay_tolerance', true);
  [status, json] = system([rths_exe ' simulate --controller smc --case 3 --motion ' quake ' --delay-tolerance --format json']);
  assert(status == 0, 'rths simulate --delay-tolerance failed');
  token = regexp(json, '"delay_tolerance_ms": ([-0-9.eE+]+)', 'tokens', 'once');
  assert(~isempty(token), 'delay_tolerance_ms not in the CLI output');
  assert(d.delay_tolerance_ms == str2double(token{1}), 'delay_tolerance_ms differs from rths simulate');
  assert(d.delay_tolerance_ms > 0 && strcmp(d.margin_basis, 'non-smooth') && ~d.delay_tolerance_capped);
  assert(isnan(r.delay_tolerance_ms));

  h = rths.simulate('controller', 'pi-p', 'motion', quake, 'history', true);
  assert(numel(h.history.t_s) == h.ticks && numel(h.history.x_m_m) == h.ticks);

  % evaluate: rows equal simulate, the same for 1 and 2 threads, errors as rows.
  X = [3.3 1.19e6; 2.1 1.1e6; 4.5 1.25e6; 3.0 -1e6];
  Y2 = rths.evaluate(X, 'parameters', {'a3', 'ke'}, 'controller', 'smc', 'case', 3, 'motion', quake, ...
                     'outputs', {'J2', 'J4', 'force_margin', 'status'}, 'threads', 2);
  Y1 = rths.evaluate(X, 'parameters', {'a3', 'ke'}, 'controller', 'smc', 'case', 3, 'motion', quake, ...
                     'outputs', {'J2', 'J4', 'force_margin', 'status'}, 'threads', 1);
  assert(isequal(size(Y2), [4 4]));
  assert(isequaln(Y1, Y2), 'evaluate depends on the thread count');
  for i = 1:3
    s = rths.simulate('controller', 'smc', 'case', 3, 'motion', quake, 'plant', struct('a3', X(i, 1), 'ke', X(i, 2)));
    assert(Y2(i, 1) == s.J2 && Y2(i, 2) == s.J4 && Y2(i, 3) == s.force_margin, sprintf('row %d differs from simulate', i));
  end
  assert(Y2(4, 4) == 3 && isnan(Y2(4, 2)), 'a plant with ke < 0 is an error row');

  % Bad input: error('rths:input', ...) naming the argument.
  expect_error(@() rths.simulate('controller', 'pid'), 'unknown controller type ''pid''');
  expect_error(@() rths.simulate('controller', 'smc', 'params', struct('lamda', 2)), 'unknown parameter ''lamda''');
  expect_error(@() rths.simulate('controller', 'pi-p', 'plant', struct('a4', 1)), 'plant: unknown parameter ''a4''');
  expect_error(@() rths.simulate('controller', 'pi-p', 'case', 7), 'unknown benchmark case 7');
  expect_error(@() rths.simulate('controler', 'pi-p'), 'unknown option ''controler''');
  expect_error(@() rths.simulate('controller'), 'expected name/value pairs');
  expect_error(@() rths.evaluate(zeros(2, 3), 'parameters', {'a3', 'ke'}, 'controller', 'pi-p'), ...
               'X: 3 columns for 2 parameters');
  expect_error(@() rths.evaluate(zeros(2, 1), 'parameters', {'a33'}, 'controller', 'pi-p'), ...
               'parameters: unknown parameter ''a33''');
  expect_error(@() rths.evaluate(zeros(2, 1), 'parameters', {'a3'}, 'controller', 'pi-p', 'outputs', {'J10'}), ...
               'outputs: ''J10''');
  expect_error(@() rths.evaluate('x', 'parameters', {'a3'}, 'controller', 'pi-p'), 'X: expected a real double matrix');
  expect_error(@() rths.run(fullfile(work_dir, 'missing.toml')), 'missing.toml');
  expect_error(@() rths.evaluate(zeros(2, 1), 'parameters', {'a3'}, 'controller', 'pi-p', 'threads', NaN), ...
               'threads = nan: expected a whole number');
  expect_error(@() rths.evaluate(zeros(2, 1), 'parameters', {'a3'}, 'controller', 'pi-p', 'threads', 1.5), ...
               'threads = 1.5');

  % A study: run, read back, and the mean J4 of the ok runs against rths summary's.
  study = fullfile(work_dir, 'm.toml');
  out = fullfile(work_dir, 'm.h5');
  f = fopen(study, 'w');
  fprintf(f, 'name = "m"\nseed = 2\nsamples = 7\ncases = [1, 3]\nmotions = ["%s"]\noutput = "%s"\n', quake, out);
  fprintf(f, '[controllers.PI-P]\ntype = "pi-p"\n[controllers.SMC]\ntype = "smc"\n');
  fclose(f);
  s = rths.run(study, 'threads', 2);
  assert(s.complete && s.runs == 32 && s.runs_done_now == 32);
  T = rths.read_results(out);
  assert(numel(T.J4) == 32 && iscellstr(T.controller) && numel(T.controller) == 32);
  expect_error(@() rths.run(study, 'threads', NaN), 'threads = nan');
  % Every number column equals `rths export`'s, bit for bit (Inf and NaN included).
  [status, csv] = system([rths_exe ' export ' out]);
  assert(status == 0);
  lines = strsplit(strtrim(csv), "\n");
  header = strsplit(lines{1}, ',');
  cells = cellfun(@(l) strsplit(l, ','), lines(2:end), 'UniformOutput', false);
  assert(isequal(fieldnames(T)', header), 'read_results has the columns of rths export, in its order');
  for k = 1:numel(header)
    name = header{k};
    values = cellfun(@(c) c{k}, cells, 'UniformOutput', false);
    if any(strcmp(name, {'controller', 'case', 'motion', 'status', 'margin_basis'}))
      assert(isequal(T.(name)(:), values(:)), sprintf('column %s differs from rths export', name));
    else
      assert(isequaln(T.(name)(:), str2double(values(:))), sprintf('column %s differs from rths export', name));
    end
  end
  assert(all(T.delay_margin_ms > 0), 'the delay margins are read, not zeros');
  assert(all(strcmp(T.margin_basis(strcmp(T.controller, 'PI-P')), 'exact')), 'PI-P''s margins are exact');
  [status, json] = system([rths_exe ' summary ' out ' --format json']);
  assert(status == 0);
  rows = first_table_rows(json);
  checked = 0;
  for i = 1:numel(rows)
    row = rows(i);
    if iscell(rows), row = rows{i}; end
    if ~strcmp(row.J, 'J4'), continue; end
    pick = strcmp(T.controller, row.controller) & strcmp(T.case, case_of(row)) & strcmp(T.status, 'ok');
    assert(abs(mean(T.J4(pick)) - row.mean) <= 1e-12 * abs(row.mean), 'mean J4 differs from rths summary');
    checked = checked + 1;
  end
  assert(checked == 4, sprintf('%d combinations checked, expected 4', checked));

  % examples/matlab/compare_controllers.m: its means are rths summary's.
  addpath(fullfile(fileparts(mfilename('fullpath')), '..', '..', 'examples', 'matlab'));
  example_dir = fullfile(work_dir, 'example');
  mkdir(example_dir);
  means = compare_controllers(quake, 4, example_dir);
  [status, json] = system([rths_exe ' summary ' fullfile(example_dir, 'compare.h5') ' --format json']);
  assert(status == 0);
  rows = first_table_rows(json);
  controllers = {'PI-P', 'SMC'};
  checked = 0;
  for i = 1:numel(rows)
    row = rows(i);
    if iscell(rows), row = rows{i}; end
    if ~strcmp(row.J, 'J4'), continue; end
    c = find(strcmp(controllers, row.controller));
    k = str2double(case_of(row));
    assert(abs(means(c, k) - row.mean) <= 1e-12 * abs(row.mean), 'the example''s mean differs from rths summary');
    checked = checked + 1;
  end
  assert(checked == 8, sprintf('%d example combinations checked, expected 8', checked));

  % A controller written in Python (type = "python"): the MEX loads librths_python.so as the
  % command does; examples/python/pi_p_controller.py gives the built-in PI-P's bits.
  script = fullfile(fileparts(mfilename('fullpath')), '..', '..', 'examples', 'python', 'pi_p_controller.py');
  py_study = fullfile(work_dir, 'py.toml');
  py_out = fullfile(work_dir, 'py.h5');
  f = fopen(py_study, 'w');
  fprintf(f, 'name = "py"\nseed = 2\nsamples = 3\ncases = [1]\nmotions = ["%s"]\noutput = "%s"\n', quake, py_out);
  fprintf(f, '[controllers.PI-P]\ntype = "pi-p"\n[controllers.PI-P-python]\ntype = "python"\nscript = "%s"\nclass = "PiP"\n', script);
  fclose(f);
  s = rths.run(py_study, 'threads', 2);
  assert(s.complete && s.runs == 8 && s.runs_not_ok == 0);
  T = rths.read_results(py_out);
  built_in = T.J4(strcmp(T.controller, 'PI-P'));
  python = T.J4(strcmp(T.controller, 'PI-P-python'));
  assert(numel(python) == 4 && isequal(typecast(python, 'uint64'), typecast(built_in, 'uint64')), ...
         'the Python PI-P differs from the built-in PI-P');
  disp('test_rths: all checks passed');
end

function rows = first_table_rows(json)
% The statistics table of `rths summary --format json` (the first), whichever way jsondecode
% shapes the list of tables.
  tables = jsondecode(json);
  if iscell(tables), t = tables{1}; else, t = tables(1); end
  rows = t.rows;
end

function c = case_of(row)
% The row's case label: jsondecode renames the key "case", a keyword (Octave: xCase).
  names = fieldnames(row);
  c = row.(names{find(strcmpi(names, 'case') | strcmpi(names, 'xCase') | strcmpi(names, 'x_case'), 1)});
end

function expect_error(f, fragment)
  try
    f();
  catch e
    assert(strcmp(e.identifier, 'rths:input'), sprintf('identifier %s for: %s', e.identifier, e.message));
    assert(~isempty(strfind(e.message, fragment)), sprintf('message "%s" lacks "%s"', e.message, fragment));
    return;
  end
  error('test:noerror', 'expected an error containing "%s"', fragment);
end
