% The Octave control package's lqe and dlqe on the Trainer-60 lateral model (paper eq. 48) with the
% measured outputs phi and p: the references of the unit test "estimation: the Kalman-Bucy gain and
% the per-sample Kalman gain agree with Octave's lqe and dlqe" (tests/unit/estimation/test_kalman_bucy.cpp).
% Regenerate by hand (apt-get install octave-control):
%   octave-cli --no-gui --quiet data/octave/estimator_oracle.m > data/octave/estimator_oracle.json
pkg load control
A = [-0.7724, 0, -18.9671, 9.0867; 1.9247, -19.9149, 7.7565, 0; 69.1314, -23.8689, -2.5966, 0; 0, 1, 0, 0];
B = [0, 2.2582; -23.8289, 1.5015; -11.7532, -15.2855; 0, 0];
C = [0, 0, 0, 1; 0, 1, 0, 0];
W = diag([0.05, 0.01, 0.01, 0]);   % continuous intensity [unit^2/s]
V = diag([1e-7, 3e-7]);            % continuous intensity [unit^2 s] (phi, p)
dt = 0.01;
[L, P] = lqe(A, eye(4), C, W, V);
Phi = expm(A * dt);
Qd = diag([5e-4, 1e-4, 1e-4, 1e-8]);  % per sample
R = diag([1e-5, 3e-5]);               % per sample (phi, p)
[M, Pd] = dlqe(Phi, eye(4), C, Qd, R);
function s = mat(X)
  rows = cell(1, rows(X));
  for i = 1:size(X, 1)
    rows{i} = ["[", strjoin(arrayfun(@(x) sprintf("%.17g", x), X(i, :), "UniformOutput", false), ", "), "]"];
  end
  s = ["[", strjoin(rows, ", "), "]"];
end
printf("{\n");
printf("  \"A\": %s,\n  \"C\": %s,\n  \"W\": %s,\n  \"V\": %s,\n  \"dt\": %.17g,\n", mat(A), mat(C), mat(W), mat(V), dt);
printf("  \"lqe_L\": %s,\n  \"lqe_P\": %s,\n", mat(L), mat(P));
printf("  \"Phi\": %s,\n  \"Qd\": %s,\n  \"R\": %s,\n", mat(Phi), mat(Qd), mat(R));
printf("  \"dlqe_M\": %s,\n  \"dlqe_P\": %s,\n", mat(M), mat(Pd));
printf("  \"octave_version\": \"%s\"\n}\n", version());
