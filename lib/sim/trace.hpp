#pragma once
/// A simulation trace: named columns, one row per controller sample, preallocated.
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::sim {

class Trace {
 public:
  Trace() = default;
  Trace(std::vector<std::string> columns, Index rows);

  const std::vector<std::string>& columns() const { return columns_; }
  Index num_rows() const { return data_.rows(); }
  Index num_columns() const { return data_.cols(); }
  /// Column index by name; throws InvalidArgument naming the missing column.
  Index column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  double& at(Index row, Index col) { return data_(row, col); }
  double at(Index row, Index col) const { return data_(row, col); }
  const Matrix& data() const { return data_; }
  Vector Column(const std::string& name) const { return data_.col(column(name)); }
  /// Keeps the first `rows` rows (a run that ended early: RunHealth).
  void Truncate(Index rows) { data_.conservativeResize(rows, Eigen::NoChange); }

 private:
  std::vector<std::string> columns_;
  Matrix data_;  // rows × columns
};

}  // namespace uavmpc::sim
