#include "sim/trajectory_writer.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {
namespace fs = std::filesystem;

namespace {
void add_group(std::vector<std::string>& h, const char* prefix, int n) {
  for (int i = 1; i <= n; ++i) h.push_back(std::string(prefix) + std::to_string(i));
}
}  // namespace

TrajectoryLayout::TrajectoryLayout(const TrajectoryColumns& cols) : cols_(cols) {
  const int n = cols.dof;
  header_ = {"t"};
  add_group(header_, "x_", n);
  add_group(header_, "v_", n);
  add_group(header_, "uh_", n);
  add_group(header_, "ur_", n);
  add_group(header_, "uh_nominal_", n);
  add_group(header_, "f_meas_", n);
  if (cols.alpha_active) {
    header_.push_back("alpha");
    header_.push_back("active");
  }
  if (cols.ref_h) add_group(header_, "refh_", 2 * n);
  if (cols.ref_r) add_group(header_, "refr_", 2 * n);
  if (cols.estimation) {
    add_group(header_, "refh_est_", 2 * n);
    for (const char* m : {"kh_est_", "kr_"})
      for (int i = 1; i <= n; ++i)
        for (int j = 1; j <= 2 * n; ++j)
          header_.push_back(m + std::to_string(i) + "_" + std::to_string(j));
  }
  for (size_t i = 0; i < cols.engine_extras.size(); ++i) {
    bool dup = false;
    for (const auto& h : header_) dup = dup || h == cols.engine_extras[i];
    if (dup) continue;
    header_.push_back(cols.engine_extras[i]);
    extra_index_.push_back(static_cast<int>(i));
  }
  if (cols.energy) {
    header_.push_back("P_h");
    header_.push_back("P_r");
    for (const std::string& name : cols.safety) header_.push_back(name);
  }
}

void TrajectoryLayout::append_row(const Sample& s, std::vector<double>& row) const {
  row.push_back(s.t);
  const int n = cols_.dof;
  auto vec = [&](const Vec& v, int count) {
    for (int i = 0; i < count; ++i) row.push_back(v(i));
  };
  vec(s.z, 2 * n);
  vec(s.u_h, n);
  vec(s.u_r, n);
  vec(s.u_h_nominal, n);
  vec(s.f_meas, n);
  if (cols_.alpha_active) {
    row.push_back(s.alpha);
    row.push_back(static_cast<double>(s.active));
  }
  if (cols_.ref_h) vec(s.ref_h, 2 * n);
  if (cols_.ref_r) vec(s.ref_r, 2 * n);
  if (cols_.estimation) {
    auto mat = [&](const Mat& m) {  // row by row; NaN when the sample has none
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j)
          row.push_back(m.rows() == n && m.cols() == 2 * n ? m(i, j) : std::nan(""));
    };
    if (s.refh_est.size() == 2 * n)
      vec(s.refh_est, 2 * n);
    else
      row.insert(row.end(), 2 * n, std::nan(""));
    mat(s.kh_est);
    mat(s.kr);
  }
  for (int i : extra_index_)
    row.push_back(static_cast<size_t>(i) < s.extras.size() ? s.extras[i] : 0.0);
  if (cols_.energy) {
    const auto v = s.z.tail(n);
    row.push_back(s.u_h.dot(v));
    row.push_back(s.u_r.dot(v));
    for (size_t i = 0; i < cols_.safety.size(); ++i)
      row.push_back(i < s.safety.size() ? s.safety[i] : 0.0);
  }
}

TrajectoryWriter::TrajectoryWriter(const fs::path& path, const TrajectoryColumns& cols)
    : path_(path), layout_(cols), width_(layout_.width()), out_(path) {
  file_ = out_.stream();
  if (!file_) throw IoError("cannot write " + path_.string() + ": " + std::strerror(errno));
  std::string head;
  for (const std::string& name : layout_.header()) {
    if (!head.empty()) head += ',';
    head += name;
  }
  head += '\n';
  if (std::fwrite(head.data(), 1, head.size(), file_) != head.size()) {
    failed_ = true;
    write_errno_ = errno;
  }
  block_.reserve(kRowsPerBlock * width_);
  thread_ = std::thread([this] { writer_thread(); });
}

TrajectoryWriter::~TrajectoryWriter() {
  stop_writer();
  out_.discard();  // a no-op after close()
}

void TrajectoryWriter::write(const Sample& s) {
  layout_.append_row(s, block_);
  if (block_.size() >= kRowsPerBlock * width_) hand_over_block();
}

void TrajectoryWriter::hand_over_block() {
  if (block_.empty()) return;
  std::unique_lock lock(mu_);
  cv_.wait(lock, [&] { return queue_.size() < kMaxQueuedBlocks; });
  queue_.push_back(std::move(block_));
  block_ = {};
  block_.reserve(kRowsPerBlock * width_);
  cv_.notify_all();
}

void TrajectoryWriter::writer_thread() {
  std::string text;
  for (;;) {
    std::vector<double> rows;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return !queue_.empty() || done_; });
      if (queue_.empty()) return;
      rows = std::move(queue_.front());
      queue_.pop_front();
      cv_.notify_all();
    }
    format_rows(rows, text);
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
      std::lock_guard lock(mu_);
      failed_ = true;
      write_errno_ = errno;
    }
  }
}

// Bit-equal doubles format alike, so a value repeating one of the few fields before it in its
// row (f_meas = u_h and the ideal human's u_h_nominal = u_h on closed-form runs) is copied
// from the text already made instead of formatted again: formatting is most of a closed-form
// point's work.
void TrajectoryWriter::format_rows(const std::vector<double>& rows, std::string& text) const {
  constexpr size_t kLookBack = 8;
  std::vector<size_t> start(width_ + 1);  // where each field of the row begins in `text`
  text.clear();
  for (size_t r = 0; r + width_ <= rows.size(); r += width_) {
    const double* row = rows.data() + r;
    for (size_t c = 0; c < width_; ++c) {
      start[c] = text.size();
      const auto bits = std::bit_cast<uint64_t>(row[c]);
      size_t same = c;
      for (size_t back = 1; back <= std::min(c, kLookBack) && same == c; ++back)
        if (std::bit_cast<uint64_t>(row[c - back]) == bits) same = c - back;
      if (same == c) {
        append_double(text, row[c]);
      } else {
        char field[40];  // a copy first: appending may reallocate `text`
        const size_t n = start[same + 1] - 1 - start[same];
        text.copy(field, n, start[same]);
        text.append(field, n);
      }
      text += c + 1 == width_ ? '\n' : ',';
    }
  }
}

void TrajectoryWriter::stop_writer() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mu_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void TrajectoryWriter::close() {
  hand_over_block();
  stop_writer();
  file_ = nullptr;
  if (failed_) out_.fail(write_errno_);  // the first failure's own errno
  out_.commit();                         // flushes, closes, renames; throws naming the path
}

}  // namespace phrisim
