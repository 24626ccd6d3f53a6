// Transfer-function matrices: the minimal realisation's order against the McMillan degree known in closed
// form, its frequency response against the elements evaluated directly, and the dead-time rules.
#include <algorithm>
#include <catch2/catch.hpp>
#include <complex>

#include "core/error.hpp"
#include "models/transfer_matrix.hpp"

using namespace uavmpc;
using namespace uavmpc::models;

namespace {
using Cplx = std::complex<double>;

Cplx PolyAt(const std::vector<double>& c, Cplx s) {
  Cplx v = 0;
  for (double x : c) v = v * s + x;
  return v;
}

/// max over ω of |G_realised(jω) − G(jω)| / max(1, |G(jω)|), G evaluated element by element.
double FrequencyResponseError(const TransferMatrix& G, const ContinuousLti& r) {
  double worst = 0;
  for (double w : {0.0, 0.01, 0.3, 1.0, 2.7, 10.0, 55.0, 300.0}) {
    const Cplx s(0, w);
    const Index n = r.num_states();
    Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - r.A().cast<Cplx>();
    Eigen::MatrixXcd H = r.C().cast<Cplx>() * M.partialPivLu().solve(r.B().cast<Cplx>()) + r.D().cast<Cplx>();
    for (Index i = 0; i < G.rows; ++i)
      for (Index j = 0; j < G.cols; ++j) {
        const auto& g = G.at(i, j);
        const Cplx ref = PolyAt(g.numerator, s) / PolyAt(g.denominator, s);
        worst = std::max(worst, std::abs(H(i, j) - ref) / std::max(1.0, std::abs(ref)));
      }
  }
  return worst;
}

TransferMatrix Make(Index rows, Index cols, std::vector<TransferFunction> e) { return {rows, cols, std::move(e)}; }
TransferFunction Tf(std::vector<double> num, std::vector<double> den, double theta = 0) {
  return {std::move(num), std::move(den), theta};
}
}  // namespace

TEST_CASE("Minimal realisation: the order is the McMillan degree", "[models][transfer_matrix]") {
  struct Case {
    const char* what;
    TransferMatrix G;
    Index degree;
  };
  const std::vector<Case> cases = {
      {"[1/(s+1), 2/(s+1)]: one shared pole", Make(1, 2, {Tf({1}, {1, 1}), Tf({2}, {1, 1})}), 1},
      {"[1/(s+1); 1/(s+2)]: two poles", Make(2, 1, {Tf({1}, {1, 1}), Tf({1}, {1, 2})}), 2},
      {"rank-one 2x2 of 1/(s+1)", Make(2, 2, {Tf({1}, {1, 1}), Tf({1}, {1, 1}), Tf({1}, {1, 1}), Tf({1}, {1, 1})}), 1},
      {"diag(1/(s+1), 1/(s+1)): rank-two residue",
       Make(2, 2, {Tf({1}, {1, 1}), Tf({0}, {1}), Tf({0}, {1}), Tf({1}, {1, 1})}), 2},
      {"[[1/(s+1), 1/(s+2)], [1/(s+1), 1/(s+3)]]",
       Make(2, 2, {Tf({1}, {1, 1}), Tf({1}, {1, 2}), Tf({3}, {3, 3}), Tf({1}, {1, 3})}), 3},
      {"a pole-zero cancellation (s+2)/((s+1)(s+2))", Make(1, 1, {Tf({1, 2}, {1, 3, 2})}), 1},
      {"[[1/(s+1), 1/(s+1)^2]]: a double pole needs two states", Make(1, 2, {Tf({1}, {1, 1}), Tf({1}, {1, 2, 1})}), 2},
      {"static gains [[2, 0], [0, -1]] and biproper (s+3)/(s+1)",
       Make(2, 2, {Tf({2}, {1}), Tf({0}, {1}), Tf({0}, {1}), Tf({1, 3}, {1, 1})}), 1},
      {"all static", Make(1, 2, {Tf({2}, {1}), Tf({-3}, {4})}), 0},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    const auto r = MinimalRealization(c.G);
    CHECK(r.model.num_states() == c.degree);
    CHECK(r.model.num_inputs() == c.G.cols);
    CHECK(r.model.num_outputs() == c.G.rows);
    CHECK(FrequencyResponseError(c.G, r.model) < 1e-12);
  }
}

TEST_CASE("Minimal realisation of the eq. 48 rate subsystem: 3 states, the TF matrix's response",
          "[models][transfer_matrix]") {
  // p and r from delta_a and delta_r of the Trainer-60 (paper eq. 48 without the phi -> v gravity term):
  // each element has the common third-order denominator det(sI - A3); ss2tf by hand in numpy, 10 digits.
  const std::vector<double> den = {1.0, 23.2839, 1565.460212, 25424.44407};
  const TransferMatrix G =
      Make(2, 2,
           {Tf({-23.8289, -171.4432599, -30934.12649}, den), Tf({1.5015, -109.1570697, 3660.418942}, den),
            Tf({-11.7532, 325.6276568, 258.526782}, den), Tf({-15.2855, -195.94235, 2742.414769}, den)});
  const auto r = MinimalRealization(G);
  CHECK(r.model.num_states() == 3);
  // The rounding of the coefficients to 10 digits is what remains.
  CHECK(FrequencyResponseError(G, r.model) < 1e-8);
  // SLICOT's own tolerance n²·ε keeps the two near-cancelling copies of the denominator.
  CHECK(MinimalRealization(G, 0.0).model.num_states() == 6);
  // Its poles are the subsystem's: the Dutch roll −2.952 ± 38.133j and the roll mode −17.380.
  Eigen::VectorXcd ev = r.model.A().eigenvalues();
  std::vector<double> re, im;
  for (Index i = 0; i < 3; ++i) re.push_back(ev(i).real()), im.push_back(std::abs(ev(i).imag()));
  std::sort(re.begin(), re.end());
  CHECK(re[0] == Catch::Detail::Approx(-17.38006232).epsilon(1e-8));
  CHECK(*std::max_element(im.begin(), im.end()) == Catch::Detail::Approx(38.13315251).epsilon(1e-8));
}

TEST_CASE("Transfer-matrix dead times become input delays, one per column", "[models][transfer_matrix]") {
  const auto r = MinimalRealization(
      Make(2, 2, {Tf({1}, {1, 1}, 0.3), Tf({0}, {1}, 9.0), Tf({2}, {1, 2}, 0.3), Tf({1}, {2, 1}, 0.05)}));
  REQUIRE(r.input_delays.size() == 2);
  CHECK(r.input_delays[0] == 0.3);
  CHECK(r.input_delays[1] == 0.05);  // the zero element's 9 s is ignored
  CHECK(r.input_sources == std::vector<Index>{0, 1});
  const auto zero = ColumnChannels(Make(1, 1, {Tf({0}, {1}, 2.0)}));
  CHECK(zero.delays == std::vector<double>{0.0});
  CHECK(zero.sources == std::vector<Index>{0});
}

TEST_CASE("Differing dead times within a column fan the input out into channels (Wood-Berry)",
          "[models][transfer_matrix]") {
  // Wood & Berry (1973): reflux and steam to top and bottom compositions, dead times [[1, 3], [7, 3]] min.
  const TransferMatrix G = Make(
      2, 2, {Tf({12.8}, {16.7, 1}, 1), Tf({-18.9}, {21, 1}, 3), Tf({6.6}, {10.9, 1}, 7), Tf({-19.4}, {14.4, 1}, 3)});
  const auto r = MinimalRealization(G);
  // reflux at 1 min and steam at 3 min first, then reflux's second dead time, 7 min.
  CHECK(r.input_sources == std::vector<Index>{0, 1, 0});
  CHECK(r.input_delays == std::vector<double>{1, 3, 7});
  CHECK(r.model.num_inputs() == 3);
  CHECK(r.model.num_states() == 4);  // four distinct first-order elements, none shared
  // Σ_k C (jωI − A)^{-1} B_k e^{−jωθ_k} against every element with its own dead time, evaluated directly.
  double worst = 0;
  for (double w : {0.0, 0.01, 0.07, 0.3, 1.0, 4.0}) {
    const Cplx s(0, w);
    const Index n = r.model.num_states();
    Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - r.model.A().cast<Cplx>();
    Eigen::MatrixXcd H =
        r.model.C().cast<Cplx>() * M.partialPivLu().solve(r.model.B().cast<Cplx>()) + r.model.D().cast<Cplx>();
    Eigen::MatrixXcd Gd = Eigen::MatrixXcd::Zero(2, 2);
    for (Index k = 0; k < 3; ++k) Gd.col(r.input_sources[k]) += H.col(k) * std::exp(-s * r.input_delays[k]);
    for (Index i = 0; i < 2; ++i)
      for (Index j = 0; j < 2; ++j) {
        const auto& g = G.at(i, j);
        const Cplx ref = PolyAt(g.numerator, s) / PolyAt(g.denominator, s) * std::exp(-s * g.dead_time);
        worst = std::max(worst, std::abs(Gd(i, j) - ref) / std::max(1.0, std::abs(ref)));
      }
  }
  CHECK(worst < 1e-12);
  // Folded back onto the two inputs, the model is G without its dead times.
  const ContinuousLti folded = FoldChannels(r.model, r.input_sources, 2);
  CHECK(folded.num_inputs() == 2);
  CHECK(FrequencyResponseError(G, folded) < 1e-12);
  // Channels still share states: in [[1/(s+1) e^{-s}, 0], [1/(s+1) e^{-2s}, 1/(s+1) e^{-s}]] the channels of
  // y2's two elements drive one mode (the residue [[1, 0, 0], [0, 1, 1]] at −1 has rank 2).
  const auto shared =
      MinimalRealization(Make(2, 2, {Tf({1}, {1, 1}, 1), Tf({0}, {1}), Tf({1}, {1, 1}, 2), Tf({1}, {1, 1}, 1)}));
  CHECK(shared.input_sources == std::vector<Index>{0, 1, 0});
  CHECK(shared.input_delays == std::vector<double>{1, 1, 2});
  CHECK(shared.model.num_states() == 2);
}

TEST_CASE("Malformed transfer matrices are rejected", "[models][transfer_matrix]") {
  CHECK_THROWS_AS(MinimalRealization(Make(1, 2, {Tf({1}, {1, 1})})), InvalidArgument);
  CHECK_THROWS_AS(MinimalRealization(Make(1, 1, {Tf({1, 0, 0}, {1, 1})})), InvalidArgument);  // improper
  CHECK_THROWS_AS(MinimalRealization(Make(0, 0, {})), InvalidArgument);
}
