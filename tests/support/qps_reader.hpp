#pragma once
/// Header-only reader for the .qps benchmark format of data/qp (see data/qp/README.md):
///
///   # comment lines
///   n <n>   mA <mA>   steps <N>
///   H    n rows of n numbers          A    mA rows of n numbers
///   lb   n numbers                    ub   n numbers
///   then N times:  step <k>  f (n)  lbA (mA)  ubA (mA)  x (n)
///
/// The problem of every step is  min ½xᵀHx + fᵀx  s.t.  lb ≤ x ≤ ub,  lbA ≤ A x ≤ ubA, with x the
/// reference solution. Numbers are parsed with strtod, so "inf", "-inf", "nan" are accepted
/// (NaN is rejected). Any malformed input throws std::runtime_error naming the file and line.
#include <Eigen/Dense>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace uavmpc::test {

struct QpsStep {
  Eigen::VectorXd f;    // n
  Eigen::VectorXd lbA;  // mA
  Eigen::VectorXd ubA;  // mA
  Eigen::VectorXd x;    // n, reference solution
};

struct QpsSequence {
  int n = 0;
  int mA = 0;
  Eigen::MatrixXd H;   // n×n
  Eigen::MatrixXd A;   // mA×n
  Eigen::VectorXd lb;  // n
  Eigen::VectorXd ub;  // n
  std::vector<QpsStep> steps;
};

namespace detail {

class QpsTokenizer {
 public:
  QpsTokenizer(std::istream& in, std::string name) : name_(std::move(name)) {
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream ls(line);
      std::string tok;
      while (ls >> tok) tokens_.push_back({tok, lineno});
    }
  }

  [[noreturn]] void Fail(const std::string& what) const {
    const int line = pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 0 : tokens_.back().line);
    throw std::runtime_error(name_ + ":" + std::to_string(line) + ": " + what);
  }

  bool AtEnd() const { return pos_ >= tokens_.size(); }

  const std::string& Next(const std::string& expecting) {
    if (AtEnd()) Fail("unexpected end of file, expecting " + expecting);
    return tokens_[pos_++].text;
  }

  void Expect(const std::string& keyword) {
    const std::string& t = Next("'" + keyword + "'");
    if (t != keyword) {
      --pos_;
      Fail("expected '" + keyword + "', got '" + t + "'");
    }
  }

  double Number(const std::string& what) {
    const std::string& t = Next(what);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || std::isnan(v) || (errno == ERANGE && std::isinf(v))) {
      --pos_;
      Fail("expected a number for " + what + ", got '" + t + "'");
    }
    return v;
  }

  int Integer(const std::string& what, int min_value) {
    const std::string& t = Next(what);
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || v < min_value || v > 1000000) {
      --pos_;
      Fail("expected an integer >= " + std::to_string(min_value) + " for " + what + ", got '" + t + "'");
    }
    return static_cast<int>(v);
  }

  Eigen::VectorXd Vec(const std::string& keyword, int size) {
    Expect(keyword);
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = Number(keyword + "[" + std::to_string(i) + "]");
    return v;
  }

  Eigen::MatrixXd Mat(const std::string& keyword, int rows, int cols) {
    Expect(keyword);
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        m(i, j) = Number(keyword + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
    return m;
  }

 private:
  struct Token {
    std::string text;
    int line;
  };
  std::string name_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
};

}  // namespace detail

/// Parse a .qps stream (name is used in error messages).
inline QpsSequence ParseQps(std::istream& in, const std::string& name = "<qps>") {
  detail::QpsTokenizer tok(in, name);
  QpsSequence seq;
  tok.Expect("n");
  seq.n = tok.Integer("n", 1);
  tok.Expect("mA");
  seq.mA = tok.Integer("mA", 0);
  tok.Expect("steps");
  const int steps = tok.Integer("steps", 0);
  seq.H = tok.Mat("H", seq.n, seq.n);
  seq.A = tok.Mat("A", seq.mA, seq.n);
  seq.lb = tok.Vec("lb", seq.n);
  seq.ub = tok.Vec("ub", seq.n);
  seq.steps.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    tok.Expect("step");
    const int index = tok.Integer("step index", 0);
    if (index != k) tok.Fail("expected step " + std::to_string(k) + ", got " + std::to_string(index));
    QpsStep s;
    s.f = tok.Vec("f", seq.n);
    s.lbA = tok.Vec("lbA", seq.mA);
    s.ubA = tok.Vec("ubA", seq.mA);
    s.x = tok.Vec("x", seq.n);
    for (int i = 0; i < seq.n; ++i)
      if (!std::isfinite(s.f[i]) || !std::isfinite(s.x[i])) tok.Fail("f and x must be finite");
    seq.steps.push_back(std::move(s));
  }
  if (!tok.AtEnd()) tok.Fail("trailing content after the last step");
  if (!seq.H.allFinite()) throw std::runtime_error(name + ": H must be finite");
  if (seq.mA > 0 && !seq.A.allFinite()) throw std::runtime_error(name + ": A must be finite");
  return seq;
}

/// Read a .qps file.
inline QpsSequence ReadQps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return ParseQps(in, path);
}

}  // namespace uavmpc::test
