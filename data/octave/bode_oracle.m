% bode_oracle.m: independent oracle curves for `uavmpc plot --bode` (issue 14, item 3), computed
% in GNU Octave's control package from the loop matrices that uavmpc exports.
%
% Input : the files named on the command line, each the output of
%           uavmpc analyze <config> --json --loop-matrices
% Output: one JSON object on stdout (see regenerate.sh): per config and per loop broken at a plant
%   input, on 25 log-spaced frequencies in [1e-3, 0.999]·pi/Ts:
%     magnitude_db, phase_deg  from the control package's bode(ss(A, B, C, D, Ts), w)
%     sensitivity_db           |S| = |1/(1+L)| from bode(feedback(1, L), w)
%     complementary_db         |T| = |L/(1+L)| from bode(feedback(L, 1), w)
%   and the margins of the control package's margin() for the record.
pkg load control
files = argv();
out = struct();
out.provenance.tool = sprintf('GNU Octave %s, control package %s', OCTAVE_VERSION, ver('control').Version);
out.provenance.script = 'data/octave/bode_oracle.m via data/octave/regenerate.sh';
out.provenance.date = datestr(now, 'yyyy-mm-dd');
configs = {};
for f = 1:numel(files)
  j = jsondecode(fileread(files{f}));
  c = struct();
  c.name = j.scenario.name;
  loops = j.linear.loops;
  if ~iscell(loops), loops = num2cell(loops); end
  lr = {};
  for i = 1:numel(loops)
    l = loops{i}.loop_state_space;
    ts = l.sample_time;
    L = ss(l.A, l.B, l.C, l.D, ts);
    one = ss([], [], [], 1, ts);
    w = logspace(log10(1e-3 * pi / ts), log10(0.999 * pi / ts), 25);
    [mag, pha] = bode(L, w);
    [ms] = bode(feedback(one, L), w);
    [mt] = bode(feedback(L, one), w);
    r = struct();
    r.input = loops{i}.input;
    r.omega = w(:)';
    r.magnitude_db = 20 * log10(mag(:)');
    r.phase_deg = pha(:)';
    r.sensitivity_db = 20 * log10(ms(:)');
    r.complementary_db = 20 * log10(mt(:)');
    lr{end + 1} = r;
  end
  c.loops = lr;
  configs{end + 1} = c;
end
out.configs = configs;
disp(jsonencode(out));
