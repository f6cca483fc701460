% BUILD_MEX  Builds rths_mex with MATLAB's mex (R2018a API) against an installed rths.
%
%   cd matlab; build_mex('/usr/local')      % the prefix rths was installed to (cmake --install)
%
% Untested here: CI builds and tests the same source with GNU Octave (octave-cli). Needs a C++20
% compiler that MATLAB's mex is set up to use (mex -setup C++).
function build_mex(prefix)
  if nargin < 1, prefix = '/usr/local'; end
  inc = fullfile(prefix, 'include');
  lib = fullfile(prefix, 'lib');
  here = fileparts(mfilename('fullpath'));
  mex('-R2018a', ['-I' inc], ['-L' lib], '-lrths', 'CXXFLAGS=$CXXFLAGS -std=c++20', ...
      ['LDFLAGS=$LDFLAGS -Wl,-rpath,' lib], '-outdir', here, fullfile(here, 'rths_mex.cpp'));
end
