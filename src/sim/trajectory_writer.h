// Streams samples to trajectory.csv: header t,x_*,v_*,uh_*,ur_*, then the extras; numbers in
// shortest round-trip form. Written to PATH.part and renamed by close(), so a file under the
// final name is always complete.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/sample.h"

namespace phrisim {

struct TrajectoryColumns {
  int dof = 1;
  bool alpha_active = false;               // `alpha`, `active` columns (arbitration/switching)
  std::vector<std::string> engine_extras;  // Engine::extra_columns()
};

class TrajectoryWriter {
 public:
  // Throws RunError naming the path when it cannot be created.
  TrajectoryWriter(const std::filesystem::path& path, const TrajectoryColumns& cols);
  ~TrajectoryWriter();  // an unclosed writer removes its .part file
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void write(const Sample& s);
  // Flushes, closes and renames PATH.part to PATH. Throws RunError on any write failure.
  void close();
  const std::vector<std::string>& header() const { return header_; }

 private:
  void flush();
  std::filesystem::path path_, part_;
  TrajectoryColumns cols_;
  std::vector<std::string> header_;
  std::vector<int> extra_index_;  // engine extras kept (names not already in the header)
  std::FILE* file_ = nullptr;
  std::string buf_;
  bool failed_ = false;
};

}  // namespace phrisim
