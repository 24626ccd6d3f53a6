// The model blocks (`transfer_function`, `state_space`) and the `plant` block on the schema
// (schema.hpp). A model block's keys depend on each other (a matrix numerator asks for a matrix
// denominator; A's size for B's): they are declared one by one here, for the unknown-key check,
// --print-config and the reference table, and read together by the block's Then.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "loader_detail.hpp"
#include "models/transfer_matrix.hpp"
#include "scenario/limits.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario::schema {
namespace {

/// A list whose first item is a list: the matrix form of a numerator or denominator.
bool IsListOfLists(const Node& n) { return n.is_sequence() && n.size() > 0 && n.at(0).is_sequence(); }

/// One SISO element's coefficients (a SISO transfer function, or one element of a matrix).
models::TransferFunction ParseCoefficients(const Node& num, const Node& den) {
  models::TransferFunction g;
  g.numerator = num.AsDoubleList();
  g.denominator = den.AsDoubleList();
  for (double v : g.numerator)
    if (!std::isfinite(v)) num.FailGot("coefficients must be finite");
  for (double v : g.denominator)
    if (!std::isfinite(v)) den.FailGot("coefficients must be finite");
  if (g.numerator.empty()) num.Fail("must have at least one coefficient");
  if (g.denominator.size() > static_cast<std::size_t>(limits::kMaxStates) + 1)
    den.Fail(fmt::format("has degree {}; a model has at most {} states (docs/reliability.md, Limits)",
                         g.denominator.size() - 1, limits::kMaxStates));
  if (g.denominator.empty()) den.Fail("must have at least one coefficient");
  if (g.denominator.front() == 0.0) den.FailGot("the leading coefficient must not be 0");
  std::size_t lead = 0;
  while (lead + 1 < g.numerator.size() && g.numerator[lead] == 0.0) ++lead;
  if (g.numerator.size() - lead > g.denominator.size())
    num.Fail("the transfer function is not proper: numerator degree " + std::to_string(g.numerator.size() - lead - 1) +
             " exceeds denominator degree " + std::to_string(g.denominator.size() - 1));
  return g;
}

void ParseTransferFunction(const Node& tf, const Node& num, const Node& den, ModelSpec& m) {
  m.kind = ModelSpec::Kind::kTransferFunction;
  m.tf = ParseCoefficients(num, den);
  const Node dead = tf["dead_time"];
  if (dead.defined()) {
    m.tf.dead_time = dead.AsFinite();
    if (m.tf.dead_time < 0) dead.FailGot("must be >= 0 s");
  }
}

/// The matrix form (docs/scenario-schema.md, "Transfer-function matrices"): numerator p lists of m coefficient
/// lists; denominator the same shape or one list shared by every element; dead_time one value or p × m.
void ParseTransferMatrix(const Node& tf, const Node& num, const Node& den, ModelSpec& m) {
  m.kind = ModelSpec::Kind::kTransferMatrix;
  auto& G = m.tf_matrix;
  G.rows = static_cast<Index>(num.size());
  G.cols = static_cast<Index>(num.at(0).size());
  if (G.rows > limits::kMaxSignals || G.cols > limits::kMaxSignals)
    num.Fail(
        fmt::format("has {} rows (outputs) and {} columns (inputs); a model has at most {} of each "
                    "(docs/reliability.md, Limits)",
                    G.rows, G.cols, limits::kMaxSignals));
  const bool shared_den = !IsListOfLists(den);
  if (!shared_den && static_cast<Index>(den.size()) != G.rows)
    den.Fail(
        fmt::format("must have numerator's {} rows, or be one coefficient list shared by all elements (got {} rows)",
                    G.rows, den.size()));
  Matrix theta = Matrix::Zero(G.rows, G.cols);
  const Node dead = tf["dead_time"];
  if (dead.defined()) {
    if (dead.is_scalar()) {
      theta.setConstant(dead.AsFinite());
    } else {
      theta = dead.AsMatrix();
      if (theta.rows() != G.rows || theta.cols() != G.cols)
        dead.Fail(fmt::format("must be one value or {}x{}, one per element (got {}x{})", G.rows, G.cols, theta.rows(),
                              theta.cols()));
    }
    if (!theta.allFinite() || (theta.array() < 0).any()) dead.FailGot("must be >= 0 s");
  }
  Index appended = 0;
  for (Index i = 0; i < G.rows; ++i) {
    const Node num_row = num.at(static_cast<std::size_t>(i));
    num_row.RequireSequence();
    if (static_cast<Index>(num_row.size()) != G.cols)
      num_row.Fail(
          fmt::format("must have {} elements, one per input, like the first row (got {})", G.cols, num_row.size()));
    const Node den_row = shared_den ? den : den.at(static_cast<std::size_t>(i));
    if (!shared_den) {
      den_row.RequireSequence();
      if (static_cast<Index>(den_row.size()) != G.cols)
        den_row.Fail(
            fmt::format("must have {} elements, one per input, like the numerator (got {})", G.cols, den_row.size()));
    }
    for (Index j = 0; j < G.cols; ++j) {
      G.elements.push_back(ParseCoefficients(num_row.at(static_cast<std::size_t>(j)),
                                             shared_den ? den : den_row.at(static_cast<std::size_t>(j))));
      G.elements.back().dead_time = theta(i, j);
      if (!models::IsZero(G.elements.back())) appended += static_cast<Index>(G.elements.back().denominator.size()) - 1;
    }
  }
  if (appended > limits::kMaxStates)
    den.Fail(
        fmt::format("the elements have {} states in all before the minimal realisation; at most {} "
                    "(docs/reliability.md, Limits)",
                    appended, limits::kMaxStates));
  try {
    auto r = models::MinimalRealization(G);
    const bool fans_out = static_cast<Index>(r.input_sources.size()) > G.cols;
    const models::ContinuousLti folded = fans_out ? models::FoldChannels(r.model, r.input_sources, G.cols) : r.model;
    m.A = folded.A();
    m.B = folded.B();
    m.C = folded.C();
    m.D = folded.D();
    m.input_delays.assign(r.input_delays.begin(), r.input_delays.begin() + G.cols);  // channel j: u_j's smallest
    if (fans_out) m.channels = std::move(r);
  } catch (const InvalidArgument& e) {
    (dead.defined() ? dead : tf).Fail(e.what());
  }
}

void ParseTransferBlock(const Node& tf, ModelSpec& m) {
  const Node num = tf["numerator"], den = tf["denominator"];
  if (IsListOfLists(num))
    ParseTransferMatrix(tf, num, den, m);
  else
    ParseTransferFunction(tf, num, den, m);
}

void ParseStateSpace(const Node& ss, ModelSpec& m) {
  m.kind = ModelSpec::Kind::kStateSpace;
  const Node a = ss["A"], b = ss["B"], c = ss["C"];
  m.A = a.AsMatrix();
  m.B = b.AsMatrix();
  m.C = c.AsMatrix();
  const Index n = m.A.rows();
  if (n > limits::kMaxStates)
    a.Fail(fmt::format("has {} states; a model has at most {} (docs/reliability.md, Limits)", n, limits::kMaxStates));
  if (m.B.cols() > limits::kMaxSignals || m.C.rows() > limits::kMaxSignals)
    (m.B.cols() > limits::kMaxSignals ? b : c)
        .Fail(fmt::format("has {} inputs and {} outputs; a model has at most {} of each (docs/reliability.md, Limits)",
                          m.B.cols(), m.C.rows(), limits::kMaxSignals));
  if (m.A.cols() != n)
    a.Fail("must be square (got " + std::to_string(m.A.rows()) + "x" + std::to_string(m.A.cols()) + ")");
  if (m.B.rows() != n)
    b.Fail("must have " + std::to_string(n) + " rows, one per state (got " + std::to_string(m.B.rows()) + ")");
  if (m.C.cols() != n)
    c.Fail("must have " + std::to_string(n) + " columns, one per state (got " + std::to_string(m.C.cols()) + ")");
  const Node d = ss["D"];
  if (d.defined()) {
    m.D = d.AsMatrix();
    if (m.D.rows() != m.C.rows() || m.D.cols() != m.B.cols())
      d.Fail("must be " + std::to_string(m.C.rows()) + "x" + std::to_string(m.B.cols()) + " (got " +
             std::to_string(m.D.rows()) + "x" + std::to_string(m.D.cols()) + ")");
  } else {
    m.D = Matrix::Zero(m.C.rows(), m.B.cols());
  }
  const Node delays = ss["input_delays"];
  if (delays.defined()) {
    m.input_delays = delays.AsDoubleList();
    if (static_cast<Index>(m.input_delays.size()) != m.B.cols())
      delays.Fail("must have one entry per input (" + std::to_string(m.B.cols()) + ", got " +
                  std::to_string(m.input_delays.size()) + ")");
    for (double v : m.input_delays)
      if (!(v >= 0) || !std::isfinite(v)) delays.FailGot("must be >= 0 s");
  } else {
    m.input_delays.assign(static_cast<std::size_t>(m.B.cols()), 0.0);
  }
}

/// A key of a model block, read by the block's Then: here only its presence is checked.
Custom Part(const char* name, bool required, std::function<void(YAML::Emitter&)> emit) {
  Custom k(
      name,
      [required](const Node& n) {
        if (required && !n.defined()) n.Fail("is required but missing");
      },
      std::move(emit));
  if (required) k.Required();
  return k;
}

/// A transfer-function matrix's elements: p rows, each a flow list of m coefficient lists.
void EmitElements(YAML::Emitter& e, const models::TransferMatrix& G,
                  const std::vector<double> models::TransferFunction::*coefficients) {
  e << YAML::BeginSeq;
  for (Index i = 0; i < G.rows; ++i) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index j = 0; j < G.cols; ++j) detail::EmitList(e, G.at(i, j).*coefficients);
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

/// A model's numerator or denominator as written: one list, or a matrix's elements.
void EmitCoefficients(YAML::Emitter& e, const ModelSpec& m,
                      const std::vector<double> models::TransferFunction::*coefficients) {
  if (m.kind == ModelSpec::Kind::kTransferMatrix) return EmitElements(e, m.tf_matrix, coefficients);
  detail::EmitList(e, m.tf.*coefficients);
}

std::vector<SignalInfo> DefaultStates(Index n) {
  std::vector<SignalInfo> out;
  for (Index i = 0; i < n; ++i) out.push_back({"x" + std::to_string(i + 1), ""});
  return out;
}

/// {name, unit} of a plant signal; unit_required: inputs and outputs.
void Serialize(Archive& a, SignalInfo& info, bool unit_required) {
  a.Visit(String("name", &info.name)
              .Required()
              .Check([](const Node& n, const std::string& name) {
                if (!detail::IsIdentifier(name)) n.FailGot("must be an identifier (letters, digits, _)");
              })
              .Doc("an identifier, unique across inputs, outputs and disturbances"));
  a.Visit(String("unit", &info.unit)
              .Before([unit_required](const Node& n) {
                if (unit_required && !n.defined())
                  n.Fail("is required: state the unit of every signal (e.g. deg, rad, deg/s)");
              })
              .EmitIf(!info.unit.empty())
              .Doc(unit_required ? "its unit (required)" : "its unit")
              .DefaultText(unit_required ? "(required)" : ""));
}

}  // namespace

void Serialize(Archive& a, ModelSpec& m, const std::string& what) {
  const Node parent = a.node();
  bool tf_given = m.kind != ModelSpec::Kind::kStateSpace, ss_given = m.kind == ModelSpec::Kind::kStateSpace;
  const bool matrix = m.kind == ModelSpec::Kind::kTransferMatrix;
  auto tf =
      Map("transfer_function",
          [&m, matrix](Archive& b) {
            b.Visit(Part("numerator", true,
                         [&m](YAML::Emitter& e) { EmitCoefficients(e, m, &models::TransferFunction::numerator); })
                        .Doc("b_0 … b_m, descending powers of s (MATLAB's `tf`); or p rows of m such lists "
                             "(one per output and input: a transfer-function matrix)"));
            b.Visit(Part("denominator", true,
                         [&m](YAML::Emitter& e) { EmitCoefficients(e, m, &models::TransferFunction::denominator); })
                        .Doc("a_0 … a_n (a_0 ≠ 0, n ≥ m: proper); for a matrix the same shape as the "
                             "numerator, or one list shared by every element"));
            b.Visit(Part("dead_time", false,
                         [&m, matrix](YAML::Emitter& e) {
                           if (!matrix) return void(e << YamlNum(m.tf.dead_time));
                           const auto& G = m.tf_matrix;
                           Matrix theta(G.rows, G.cols);
                           for (Index i = 0; i < G.rows; ++i)
                             for (Index j = 0; j < G.cols; ++j) theta(i, j) = G.at(i, j).dead_time;
                           detail::EmitMatrix(e, theta);
                         })
                        .Doc("θ [s] ≥ 0; for a matrix one value or p rows of m, one per element (a column's "
                             "distinct dead times become delayed channels of its input)")
                        .DefaultText("0"));
          })
          .Optional(&tf_given)
          .Before([&parent, &what](const Node&) {  // the keys run within this call: no copies
            const bool has_tf = parent["transfer_function"].defined(), has_ss = parent["state_space"].defined();
            if (has_tf == has_ss)
              parent.Fail(what + " needs exactly one of 'transfer_function' or 'state_space'" +
                          (has_tf ? " (got both)" : " (got neither)"));
          })
          .Then([&m](const Node& n) {
            if (n.defined()) ParseTransferBlock(n, m);
          });
  auto ss =
      Map("state_space",
          [&m](Archive& b) {
            b.Visit(Part("A", true, [&m](YAML::Emitter& e) { detail::EmitMatrix(e, m.A); }).Doc("n×n, a list of rows"));
            b.Visit(Part("B", true, [&m](YAML::Emitter& e) { detail::EmitMatrix(e, m.B); }).Doc("n×m"));
            b.Visit(Part("C", true, [&m](YAML::Emitter& e) { detail::EmitMatrix(e, m.C); }).Doc("p×n"));
            b.Visit(Part("D", false, [&m](YAML::Emitter& e) { detail::EmitMatrix(e, m.D); })
                        .Doc("p×m")
                        .DefaultText("zeros"));
            b.Visit(Part("input_delays", false, [&m](YAML::Emitter& e) { detail::EmitList(e, m.input_delays); })
                        .Doc("per input [s] ≥ 0")
                        .DefaultText("zeros"));
          })
          .Optional(&ss_given)
          .Then([&m](const Node& n) {
            if (n.defined()) ParseStateSpace(n, m);
          });
  a.Visit(tf);
  a.Visit(ss);
}

void Serialize(Archive& a, PlantSpec& p) {
  const Node plant = a.node();
  Serialize(a, p.model, "plant");  // read first: the sizes of the keys below come from it
  const auto& m = p.model;
  const bool state_space = m.kind == ModelSpec::Kind::kStateSpace;
  const Index nx =
      m.kind == ModelSpec::Kind::kTransferFunction ? static_cast<Index>(m.tf.denominator.size()) - 1 : m.A.rows();
  auto signals = [](const char* name, std::vector<SignalInfo>* field, bool unit_required) {
    return ListOfMaps<SignalInfo>(name, field,
                                  [unit_required](Archive& b, SignalInfo& info) { Serialize(b, info, unit_required); })
        .ItemNotMap("must be a map with 'name' and 'unit'")
        .ItemFlow();
  };
  a.Visit(signals("inputs", &p.inputs, true)
              .Required()
              .Doc("list of `{name, unit}`, one per model input (`unit` required)"));
  a.Visit(signals("outputs", &p.outputs, true)
              .Required()
              .Then([&p, &plant](const Node&) {
                // Dimension checks that need several values, while the locations are known.
                const Index nu = detail::ModelInputs(p.model), ny = detail::ModelOutputs(p.model);
                if (static_cast<Index>(p.inputs.size()) != nu)
                  plant["inputs"].Fail("the model has " + std::to_string(nu) + " input(s) but " +
                                       std::to_string(p.inputs.size()) + " are named");
                if (static_cast<Index>(p.outputs.size()) != ny)
                  plant["outputs"].Fail("the model has " + std::to_string(ny) + " output(s) but " +
                                        std::to_string(p.outputs.size()) + " are named");
              })
              .Doc("list of `{name, unit}`, one per model output (`unit` required)"));
  a.Visit(signals("states", &p.states, false)
              .Before([state_space](const Node& n) {
                if (n.defined() && !state_space) n.Fail("state names can only be given for a state_space plant");
              })
              .Then([&p, &nx](const Node& n) {
                if (!n.defined()) return void(p.states = DefaultStates(nx));
                if (static_cast<Index>(p.states.size()) != nx)
                  n.Fail("the model has " + std::to_string(nx) + " states but " + std::to_string(p.states.size()) +
                         " are named");
              })
              .EmitIf(state_space)
              .Doc("list of `{name, unit}` (state space only; a transfer function's states are `x1 … xn`)")
              .DefaultText("`x1 … xn`"));
  a.Visit(FixedVector("initial_state", &p.initial_state, nx, "state")
              .Then([&p](const Node& n) {
                if (p.model.kind == ModelSpec::Kind::kTransferMatrix && !p.initial_state.isZero(0.0))
                  n.Fail(
                      "must be zero for a transfer-function matrix: its states are those of the minimal "
                      "realisation, in no named coordinates (give the plant as a state_space to start it away "
                      "from rest)");
              })
              .Doc("x(0)"));
  a.Visit(FixedVector("initial_input", &p.initial_input, static_cast<Index>(p.inputs.size()), "input")
              .Doc("u before t = 0"));
}

}  // namespace uavmpc::scenario::schema
