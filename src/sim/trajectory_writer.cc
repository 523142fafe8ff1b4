#include "sim/trajectory_writer.h"

#include <cerrno>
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

TrajectoryWriter::TrajectoryWriter(const fs::path& path, const TrajectoryColumns& cols)
    : path_(path), part_(path.string() + ".part"), cols_(cols) {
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
  for (size_t i = 0; i < cols.engine_extras.size(); ++i) {
    bool dup = false;
    for (const auto& h : header_) dup = dup || h == cols.engine_extras[i];
    if (dup) continue;
    header_.push_back(cols.engine_extras[i]);
    extra_index_.push_back(static_cast<int>(i));
  }
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_) throw RunError("cannot write " + part_.string() + ": " + std::strerror(errno));
  for (size_t i = 0; i < header_.size(); ++i) {
    if (i) buf_ += ',';
    buf_ += header_[i];
  }
  buf_ += '\n';
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(part_, ec);
  }
}

void TrajectoryWriter::write(const Sample& s) {
  append_double(buf_, s.t);
  auto vec = [&](const Vec& v, int from, int count) {
    for (int i = 0; i < count; ++i) {
      buf_ += ',';
      append_double(buf_, v(from + i));
    }
  };
  const int n = cols_.dof;
  vec(s.z, 0, 2 * n);
  vec(s.u_h, 0, n);
  vec(s.u_r, 0, n);
  vec(s.u_h_nominal, 0, n);
  vec(s.f_meas, 0, n);
  if (cols_.alpha_active) {
    buf_ += ',';
    append_double(buf_, s.alpha);
    buf_ += ',';
    buf_ += std::to_string(s.active);
  }
  for (int i : extra_index_) {
    buf_ += ',';
    append_double(buf_, static_cast<size_t>(i) < s.extras.size() ? s.extras[i] : 0.0);
  }
  buf_ += '\n';
  if (buf_.size() > (1u << 20)) flush();
}

void TrajectoryWriter::flush() {
  if (!file_ || buf_.empty()) return;
  if (std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size()) failed_ = true;
  buf_.clear();
}

void TrajectoryWriter::close() {
  flush();
  const bool flush_failed = std::fflush(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed_ || flush_failed || close_failed) {
    std::error_code ec;
    fs::remove(part_, ec);
    throw RunError("cannot write " + path_.string() + ": " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(part_, path_, ec);
  if (ec) throw RunError("cannot write " + path_.string() + ": " + ec.message());
}

}  // namespace phrisim
