function opts = name_value(args, known)
% RTHS.NAME_VALUE  Name/value pairs as a struct, each name one of KNOWN (error 'rths:input' otherwise).
% The other functions of the package read their options with it (Octave has no private
% functions in packages, so it is public).
  if mod(numel(args), 2) ~= 0
    error('rths:input', 'expected name/value pairs, e.g. ''controller'', ''smc''');
  end
  opts = struct();
  for i = 1:2:numel(args)
    name = args{i};
    if ~ischar(name)
      error('rths:input', 'argument %d: expected an option name', i);
    end
    if ~any(strcmp(name, known))
      error('rths:input', 'unknown option ''%s''; expected %s', name, strjoin(known, ', '));
    end
    opts.(name) = args{i + 1};
  end
end
