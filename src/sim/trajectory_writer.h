// Streams samples to trajectory.csv: header t,x_*,v_*,uh_*,ur_*, then the extras; numbers in
// shortest round-trip form. Formatting and writing run on a second thread (the loop only copies
// the row's doubles), so a long run at 1 kHz costs the simulation little. Written through an
// AtomicFile (a private temporary, a symlink or device under PATH refused)
// and renamed by close(), so a file under the final name is always complete.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "sim/sample.h"

namespace phrisim {

struct TrajectoryColumns {
  int dof = 1;
  bool alpha_active = false;               // `alpha`, `active` columns (arbitration/switching)
  std::vector<std::string> engine_extras;  // Engine::extra_columns()
  bool ref_h = false;                      // `refh_1..refh_2n` (task.ref_h_schedule given)
  // metrics.energy: `P_h`, `P_r` and these names, their values from Sample::safety (last).
  bool energy = false;
  std::vector<std::string> safety = {};
  bool ref_r = false;  // `refr_1..refr_2n` (moving references)
  // `refh_est_1..refh_est_2n`, `kh_est_<i>_<j>`, `kr_<i>_<j>` (controller.human_model:
  // estimated; i, j 1-based row and column)
  bool estimation = false;
};

// The columns of trajectory.csv and a sample's values in that order (the file and the
// in-memory TrajectoryTable share it, so they hold the same numbers).
class TrajectoryLayout {
 public:
  explicit TrajectoryLayout(const TrajectoryColumns& cols);
  const std::vector<std::string>& header() const { return header_; }
  size_t width() const { return header_.size(); }  // doubles per row
  // Appends the row of `s` (width() doubles) to `row`.
  void append_row(const Sample& s, std::vector<double>& row) const;

 private:
  TrajectoryColumns cols_;
  std::vector<std::string> header_;
  std::vector<int> extra_index_;  // engine extras kept (names not already in the header)
};

// Where a run's output samples go: trajectory.csv (TrajectoryWriter) or memory
// (TrajectoryTable).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void write(const Sample& s) = 0;
  // True once a write has failed: the run can stop instead of simulating on for nothing.
  virtual bool failed() const { return false; }
  // Completes the output; throws RunError when it cannot be.
  virtual void close() {}
};

class TrajectoryWriter : public TrajectorySink {
 public:
  // Throws RunError naming the path when it cannot be created.
  TrajectoryWriter(const std::filesystem::path& path, const TrajectoryColumns& cols);
  ~TrajectoryWriter() override;  // an unclosed writer removes its temporary
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void write(const Sample& s) override;
  // Flushes, closes and renames the temporary to PATH. Throws RunError on any write failure.
  void close() override;
  const std::vector<std::string>& header() const { return layout_.header(); }
  // True once a write has failed (disk full, file-size limit): close() will throw.
  bool failed() const override { return failed_.load(std::memory_order_relaxed); }

 private:
  static constexpr size_t kRowsPerBlock = 2048;
  static constexpr size_t kMaxQueuedBlocks = 8;
  void hand_over_block();
  void writer_thread();
  void format_rows(const std::vector<double>& rows, std::string& text) const;
  void stop_writer();

  std::filesystem::path path_;
  TrajectoryLayout layout_;
  size_t width_ = 0;           // doubles per row
  std::vector<double> block_;  // rows not yet handed to the writer thread

  AtomicFile out_;
  std::FILE* file_ = nullptr;  // out_.stream()
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::vector<double>> queue_;
  bool done_ = false;
  std::atomic<bool> failed_{false};  // a write failed (set by the writer thread)
  int write_errno_ = 0;
  std::thread thread_;
};

}  // namespace phrisim
