// Closes the loop around uavmpc::Stepper with this program's own plant integrator (docs/api.md):
// the scenario's LTI plant (its disturbance filters included) advanced by the exact zero-order
// hold x(t_{k+1}) = Φ x(t_k) + Γ w(t_k), Φ = e^{AΔt}, Γ = ∫₀^Δt e^{Aσ} dσ B, both read from
// exp([A B; 0 0] Δt) = [Φ Γ; 0 I]. Writes t, the reference, y and u per sample as CSV on stdout
// (the columns r_<y>, y_<y>, u_<u> of `uavmpc run`'s trace). This is what a flight-software or
// simulator loop does: only the Stepper is uavmpc's.
//
//   closed_loop SCENARIO.yaml [key.path=value ...] > trace.csv
//
// Built in-tree (apps/examples) and, in CI, against an installed uavmpc (find_package(uavmpc)).
#include <uavmpc/stepper.hpp>

#include <unsupported/Eigen/MatrixFunctions>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [key.path=value ...]\n", argv[0]);
    return 64;
  }
  try {
    const std::vector<std::string> overrides(argv + 2, argv + argc);
    uavmpc::Stepper ctl = uavmpc::Stepper::FromFile(argv[1], overrides);
    const uavmpc::LinearPlant p = ctl.Plant();
    for (double delay : p.input_delays)
      if (delay != 0.0) {
        std::fprintf(stderr, "%s: this example's integrator has no input dead times\n", argv[1]);
        return 2;
      }
    const double dt = ctl.sample_period();
    const Eigen::Index n = p.A.rows(), m = p.B.cols(), nu = p.num_control_inputs, nx = p.num_model_states;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
    M.topLeftCorner(n, n) = p.A * dt;
    M.topRightCorner(n, m) = p.B * dt;
    const Eigen::MatrixXd E = M.exp();
    const Eigen::MatrixXd Phi = E.topLeftCorner(n, n), Gamma = E.topRightCorner(n, m);

    std::printf("t");
    for (const auto& y : ctl.output_names()) std::printf(",r_%s", y.c_str());
    for (const auto& y : ctl.output_names()) std::printf(",y_%s", y.c_str());
    for (const auto& u : ctl.input_names()) std::printf(",u_%s", u.c_str());
    std::printf("\n");

    Eigen::VectorXd x = p.initial_state, w(m), y(p.C.rows());
    w.head(nu) = p.initial_input;
    for (long k = 0; k < ctl.num_samples(); ++k) {
      const double t = static_cast<double>(k) * dt;
      w.tail(m - nu) = ctl.DisturbanceInputs(t);
      y = p.C * x + p.D * w;  // y(t_k) with u(t_k⁻) and d(t_k): the simulator's measurement convention
      const Eigen::MatrixXd& r = ctl.ReferencePreview();
      const Eigen::VectorXd& u = ctl.Step(y, r, ctl.MeasuredDisturbances(t), x.head(nx));
      std::printf("%.12g", ctl.last_step().time);  // t_k is rounded to 1e-12 s
      for (Eigen::Index o = 0; o < y.size(); ++o) std::printf(",%.17g", r(o, 0));
      for (Eigen::Index o = 0; o < y.size(); ++o) std::printf(",%.17g", y(o));
      for (Eigen::Index i = 0; i < u.size(); ++i) std::printf(",%.17g", u(i));
      std::printf("\n");
      w.head(nu) = u;  // held over [t_k, t_{k+1})
      x = Phi * x + Gamma * w;
    }
    return 0;
  } catch (const uavmpc::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
