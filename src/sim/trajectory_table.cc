#include "sim/trajectory_table.h"

namespace phrisim {

TrajectoryTable::TrajectoryTable(const TrajectoryColumns& cols, size_t expected_rows)
    : layout_(cols), columns_(layout_.width()) {
  for (std::vector<double>& c : columns_) c.reserve(expected_rows);
  row_.reserve(layout_.width());
}

void TrajectoryTable::write(const Sample& s) {
  row_.clear();
  layout_.append_row(s, row_);
  for (size_t j = 0; j < row_.size(); ++j) columns_[j].push_back(row_[j]);
}

}  // namespace phrisim
