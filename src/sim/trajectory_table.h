// A run's trajectory in memory, one contiguous vector per trajectory.csv column, holding the
// very doubles the file would print (the same TrajectoryLayout): what the Python module hands
// out as numpy arrays without copying.
#pragma once
#include <string>
#include <vector>

#include "sim/trajectory_writer.h"

namespace phrisim {

class TrajectoryTable : public TrajectorySink {
 public:
  // `expected_rows` only reserves memory.
  explicit TrajectoryTable(const TrajectoryColumns& cols, size_t expected_rows = 0);

  void write(const Sample& s) override;
  const std::vector<std::string>& header() const { return layout_.header(); }
  size_t rows() const { return columns_.empty() ? 0 : columns_[0].size(); }
  // Column j (in header order); take_columns() moves them all out.
  const std::vector<double>& column(size_t j) const { return columns_[j]; }
  std::vector<std::vector<double>> take_columns() { return std::move(columns_); }

 private:
  TrajectoryLayout layout_;
  std::vector<std::vector<double>> columns_;
  std::vector<double> row_;
};

}  // namespace phrisim
