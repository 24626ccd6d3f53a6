#include "analysis/estimated_loop.hpp"

#include "core/error.hpp"

namespace uavmpc::analysis {

control::LinearControllerModel ComposeWithEstimator(const control::LinearControllerModel& c,
                                                    const estimation::StateEstimator& f, Index q) {
  UAVMPC_DEMAND(c.feeds_back_state, "the controller must feed back the state");
  const Index n = f.num_states(), nc = c.A.rows(), m = c.C.rows();
  UAVMPC_DEMAND(c.By.cols() == n && c.Dy.cols() == n, "the controller's state input must have the filter's size");
  const auto [G1, G2, G3] = f.SteadyStateModel(q);
  const Index nf = G1.rows();
  const Matrix E = Matrix::Identity(n, nf);
  const Matrix EG1 = E * G1, EG2 = E * G2, EG3 = E * G3;
  control::LinearControllerModel o;
  o.sample_period = c.sample_period;
  o.feeds_back_state = false;
  const Index N = nf + nc + m;
  o.A = Matrix::Zero(N, N);
  o.A.block(0, 0, nf, nf) = G1;
  o.A.block(0, nf + nc, nf, m) = G2;
  o.A.block(nf, 0, nc, nf) = c.By * EG1;
  o.A.block(nf, nf, nc, nc) = c.A;
  o.A.block(nf, nf + nc, nc, m) = c.By * EG2;
  o.C = Matrix::Zero(m, N);
  o.C.block(0, 0, m, nf) = c.Dy * EG1;
  o.C.block(0, nf, m, nc) = c.C;
  o.C.block(0, nf + nc, m, m) = c.Dy * EG2;
  o.A.bottomRows(m) = o.C;
  o.By = Matrix::Zero(N, q);
  o.By.topRows(nf) = G3;
  o.By.middleRows(nf, nc) = c.By * EG3;
  o.Dy = c.Dy * EG3;
  o.By.bottomRows(m) = o.Dy;
  o.Br = Matrix::Zero(N, c.Br.cols());
  o.Br.middleRows(nf, nc) = c.Br;
  o.Dr = c.Dr;
  o.Br.bottomRows(m) = o.Dr;
  return o;
}

}  // namespace uavmpc::analysis
