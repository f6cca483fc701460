% Runs rths_controller_trace's record PREFIX of controller TYPE ("amb", "nsmc" or "asmc")
% through the Octave transcription and compares, tick by tick over the whole record (the run's first 10 s): the
% command before the converters (relative to the record's peak) and the adapted parameters at
% the end. Errors (exit 1 under octave-cli) when either differs by more than 1e-9 relative.
function check_port(type, prefix)
  dt = 1 / 4096;
  sizes = load([prefix '.sizes']);
  f = fopen([prefix '.calls'], 'r'); calls = fread(f, [7, sizes(1)], 'double')'; fclose(f);
  f = fopen([prefix '.signals'], 'r'); sig = fread(f, [sizes(3), sizes(2)], 'double')'; fclose(f);
  tic;
  switch type
    case 'amb'
      [cmd, a] = amb_reference(calls, dt);
      rths_cmd = sig(:, 1);          % x_c
      rths_par = sig(end, 2:5);       % a0..a3
      ref_par = a(end, :);
    case {'nsmc', 'asmc'}
      [cmd, alpha] = li_smc_reference(calls, dt, strcmp(type, 'asmc'));
      stages = calls(calls(:, 1) == 1, 7);
      rths_cmd = stages(1:4:end);     % y_gc at each tick's first stage
      if strcmp(type, 'asmc')
        rths_par = sig(end, 7:8);     % alpha1, alpha2
      else
        rths_par = [54290, 221.64];
      end
      ref_par = alpha(end, :);
    otherwise
      error('unknown type %s', type);
  end
  n = min(numel(cmd), numel(rths_cmd));
  if n < sizes(2) - 1
    error('%s: %d ticks compared of %d', type, n, sizes(2));
  end
  cmd_err = max(abs(cmd(1:n) - rths_cmd(1:n))) / max(abs(cmd(1:n)));
  par_err = max(abs(ref_par - rths_par) ./ abs(ref_par));
  printf('%s: %d ticks in %.0f s; command: max |octave - rths| / peak = %.3g (peak %.6g m); ', type, n, toc, cmd_err, ...
         max(abs(cmd(1:n))));
  printf('final parameters octave [%s] rths [%s], max relative difference %.3g\n', sprintf('%.10g ', ref_par), ...
         sprintf('%.10g ', rths_par), par_err);
  if !(cmd_err <= 1e-9 && par_err <= 1e-9)
    error('%s: the C++ law and the Octave transcription differ by more than 1e-9', type);
  end
end
