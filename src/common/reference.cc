#include "common/reference.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr size_t kMaxTableBytes = size_t{64} << 20;
constexpr size_t kMaxLine = size_t{1} << 20;

std::string trim(const std::string& s, size_t& lead) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  lead = b;
  return s.substr(b, e - b);
}
}  // namespace

const char* to_string(RefTrajectory::Kind k) {
  switch (k) {
    case RefTrajectory::Kind::sine:
      return "sine";
    case RefTrajectory::Kind::multisine:
      return "multisine";
    case RefTrajectory::Kind::min_jerk:
      return "min_jerk";
    case RefTrajectory::Kind::table:
      return "table";
  }
  return "";
}

int ref_dof(const RefTrajectory& r) {
  switch (r.kind) {
    case RefTrajectory::Kind::sine:
      return static_cast<int>(r.amplitude.size());
    case RefTrajectory::Kind::multisine:
      return r.terms.empty() ? 0 : static_cast<int>(r.terms.front().amplitude.size());
    case RefTrajectory::Kind::min_jerk:
      return static_cast<int>(r.from.size());
    case RefTrajectory::Kind::table:
      return static_cast<int>(r.values.cols());
  }
  return 0;
}

RefPoint eval_ref(const RefTrajectory& r, double t) {
  const int n = ref_dof(r);
  RefPoint out{Vec::Zero(n), Vec::Zero(n), Vec::Zero(n)};
  switch (r.kind) {
    case RefTrajectory::Kind::sine:
      for (int i = 0; i < n; ++i) {
        const double w = kTwoPi * r.frequency(i), a = r.amplitude(i);
        const double th = w * t + r.phase(i);
        out.p(i) = r.offset(i) + a * std::sin(th);
        out.v(i) = a * w * std::cos(th);
        out.a(i) = -a * w * w * std::sin(th);
      }
      break;
    case RefTrajectory::Kind::multisine:
      for (const RefTrajectory::Term& term : r.terms)
        for (int i = 0; i < n; ++i) {
          const double w = kTwoPi / term.period(i), a = term.amplitude(i);
          const double th = w * t + term.phase(i);
          out.p(i) += a * std::sin(th);
          out.v(i) += a * w * std::cos(th);
          out.a(i) -= a * w * w * std::sin(th);
        }
      break;
    case RefTrajectory::Kind::min_jerk: {
      const double tau = std::clamp((t - r.t0) / r.duration, 0.0, 1.0);
      const double inside = tau > 0 && tau < 1 ? 1.0 : 0.0;
      const double t2 = tau * tau, t3 = t2 * tau;
      const double s = t3 * (10 - 15 * tau + 6 * t2);
      const double ds = inside * 30 * t2 * (1 - 2 * tau + t2) / r.duration;
      const double dds = inside * 60 * tau * (1 - 3 * tau + 2 * t2) / (r.duration * r.duration);
      const Vec d = r.to - r.from;
      out.p = r.from + s * d;
      out.v = ds * d;
      out.a = dds * d;
      break;
    }
    case RefTrajectory::Kind::table: {
      const std::vector<double>& ts = r.t;
      if (t <= ts.front()) {
        out.p = r.values.row(0).transpose();
      } else if (t >= ts.back()) {
        out.p = r.values.row(r.values.rows() - 1).transpose();
      } else {
        const size_t j =
            static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
        const double h = ts[j] - ts[j - 1], f = (t - ts[j - 1]) / h;
        const Vec p0 = r.values.row(static_cast<Eigen::Index>(j - 1)).transpose();
        const Vec p1 = r.values.row(static_cast<Eigen::Index>(j)).transpose();
        out.p = p0 + f * (p1 - p0);
        out.v = (p1 - p0) / h;
      }
      break;
    }
  }
  return out;
}

Vec ref_state(const RefTrajectory& r, double t) {
  const RefPoint q = eval_ref(r, t);
  Vec z(2 * q.p.size());
  z << q.p, q.v;
  return z;
}

RefTrajectory read_ref_table(const std::string& path, int n) {
  BoundedLineReader in(path, kMaxLine, kMaxTableBytes);
  if (!in.is_open()) {
    ReadFailure why = ReadFailure::none;
    (void)read_file_bounded(path, 0, &why);
    throw InputError(SourceLoc{path, 0, 0},
                     "cannot read the reference table: " +
                         (why == ReadFailure::none ? std::string("cannot be read")
                                                   : read_failure_text(why, kMaxTableBytes)));
  }
  RefTrajectory r;
  r.kind = RefTrajectory::Kind::table;
  r.file = path;
  std::vector<double> vals;
  std::string line;
  bool header = false;
  int header_line = 0;
  while (in.next(line)) {
    const int ln = static_cast<int>(in.line_number());
    size_t lead = 0;
    const std::string s = trim(line, lead);
    if (s.empty() || s[0] == '#') continue;
    // Split on commas, remembering each field's column (1-based).
    std::vector<std::pair<std::string, int>> fields;
    size_t start = 0;
    while (true) {
      const size_t comma = s.find(',', start);
      const std::string raw =
          s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      size_t l = 0;
      const std::string f = trim(raw, l);
      fields.emplace_back(f, static_cast<int>(lead + start + l + 1));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const SourceLoc at{path, ln, 1};
    if (static_cast<int>(fields.size()) != n + 1)
      throw InputError(at, "expected " + std::to_string(n + 1) + " columns (t and " +
                               std::to_string(n) + " position coordinate" + (n > 1 ? "s" : "") +
                               "), got " + std::to_string(fields.size()));
    if (!header) {
      header = true;
      header_line = ln;
      if (fields[0].first != "t")
        throw InputError(
            SourceLoc{path, ln, fields[0].second},
            "the first line must be a header starting with `t` (got '" + fields[0].first + "')");
      continue;
    }
    for (size_t j = 0; j < fields.size(); ++j) {
      const auto x = parse_finite_double(fields[j].first);
      if (!x)
        throw InputError(SourceLoc{path, ln, fields[j].second},
                         "expected a finite number, got '" + fields[j].first + "'");
      if (j == 0) {
        if (!r.t.empty() && !(*x > r.t.back()))
          throw InputError(SourceLoc{path, ln, fields[j].second},
                           "times must be strictly increasing (" + fmt_double(*x) + " after " +
                               fmt_double(r.t.back()) + ")");
        r.t.push_back(*x);
      } else {
        vals.push_back(*x);
      }
    }
  }
  if (!in.error().empty()) throw InputError(SourceLoc{path, 0, 0}, in.error());
  if (r.t.size() < 2)
    throw InputError(SourceLoc{path, std::max(header_line, 1), 1},
                     "the reference table needs at least two rows of numbers");
  r.values.resize(static_cast<Eigen::Index>(r.t.size()), n);
  for (size_t i = 0; i < r.t.size(); ++i)
    for (int j = 0; j < n; ++j) r.values(static_cast<Eigen::Index>(i), j) = vals[i * n + j];
  return r;
}

}  // namespace phrisim
