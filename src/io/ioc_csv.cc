#include "io/ioc_csv.h"

#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "common/paths.h"

namespace phrisim {

namespace {

constexpr size_t kMaxLineBytes = 1 << 20;
constexpr size_t kMaxCsvBytes = size_t{1} << 30;  // 1 GiB: hours of 1 kHz data

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;  // trimmed
  int col = 1;            // 1-based column of the field's first character
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    std::string_view raw =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    std::string_view t = trim(raw);
    int col = static_cast<int>(start + (t.empty() ? 0 : t.data() - raw.data())) + 1;
    out.push_back({t, col});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// The header's columns: which field holds t, x, v, uh and (all or none) ur, in that order.
struct CsvLayout {
  std::vector<std::string> names;  // every header field, in file order
  std::vector<int> cols;           // field index of t, x_1..x_n, v_1..v_n, uh_1..uh_n[, ur_..]
  int n = 0, n_ur = 0;
};

CsvLayout parse_header(const std::string& file, std::string_view line) {
  CsvLayout out;
  struct Column {
    std::string name;
    int col;
  };
  std::vector<Column> header;
  for (const Field& f : split_fields(line)) header.push_back({std::string(f.text), f.col});
  std::map<std::string, int, std::less<>> index;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i].name;
    if (name.empty())
      throw InputError(SourceLoc{file, 1, header[i].col}, "empty column name in the header");
    if (!index.emplace(name, static_cast<int>(i)).second)
      throw InputError(SourceLoc{file, 1, header[i].col}, "duplicate column '" + name + "'");
  }
  auto has = [&](const std::string& n) { return index.count(n) > 0; };
  const std::string expected = " (expected columns t,x_1..x_n,v_1..v_n,uh_1..uh_n[,ur_1..ur_n])";
  if (!has("t")) throw InputError(SourceLoc{file, 1, 1}, "missing column 't'" + expected);
  int n = 0;
  while (has("x_" + std::to_string(n + 1))) ++n;
  if (n == 0) throw InputError(SourceLoc{file, 1, 1}, "missing column 'x_1'" + expected);
  if (n > 6) throw InputError(SourceLoc{file, 1, 1}, "more than 6 DOF (x_7 present)");
  for (const char* p : {"v_", "uh_", "ur_", "x_"}) {
    std::string extra = p + std::to_string(n + 1);
    if (has(extra))
      throw InputError(SourceLoc{file, 1, header[index.find(extra)->second].col},
                       "column '" + extra + "' but only " + std::to_string(n) +
                           " position column(s) x_1..x_" + std::to_string(n));
  }
  std::vector<int>& cols = out.cols;
  cols.push_back(index.find("t")->second);
  for (const char* p : {"x_", "v_", "uh_"})
    for (int k = 1; k <= n; ++k) {
      std::string name = p + std::to_string(k);
      if (!has(name))
        throw InputError(SourceLoc{file, 1, 1}, "missing column '" + name + "'" + expected);
      cols.push_back(index.find(name)->second);
    }
  int n_ur = 0;
  for (int k = 1; k <= n; ++k) n_ur += has("ur_" + std::to_string(k)) ? 1 : 0;
  if (n_ur != 0 && n_ur != n)
    throw InputError(SourceLoc{file, 1, 1}, "ur_* columns must be all present (ur_1..ur_" +
                                                std::to_string(n) + ") or none");
  for (int k = 1; k <= n_ur; ++k) cols.push_back(index.find("ur_" + std::to_string(k))->second);
  for (const Column& c : header) out.names.push_back(c.name);
  out.n = n;
  out.n_ur = n_ur;
  return out;
}

}  // namespace

IocData read_ioc_csv(const std::filesystem::path& csv) {
  const std::string file = csv.string();
  (void)open_input_file(csv, "CSV file", "data file");  // a directory or a missing file
  // Limits enforced while reading: /dev/zero or a sparse file stops at the first limit.
  BoundedLineReader in(csv, kMaxLineBytes, kMaxCsvBytes);
  if (!in.is_open()) throw InputError(SourceLoc{file, 0, 0}, "cannot open the data file");

  std::string line;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    if (!in.next(line)) {
      if (!in.error().empty())
        throw InputError(SourceLoc{file, static_cast<int>(in.line_number()), 1},
                         in.error() + " (expected a CSV of at most " +
                             byte_size_text(kMaxCsvBytes) + ", lines of at most " +
                             byte_size_text(kMaxLineBytes) + ")");
      return false;
    }
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    return true;
  };
  if (!next_line())
    throw InputError(SourceLoc{file, 1, 1},
                     "empty file (expected a header t,x_1..x_n,v_1..v_n,uh_1..uh_n)");
  if (line.find('\0') != std::string::npos)
    throw InputError(SourceLoc{file, 1, 1}, "binary data, not a CSV header");

  const CsvLayout layout = parse_header(file, line);  // owns the names: `line` is reused
  const std::vector<int>& cols = layout.cols;
  const int n = layout.n, n_ur = layout.n_ur;
  const size_t n_fields = layout.names.size();
  std::vector<std::vector<double>> values(cols.size());
  int blank_line = 0;
  double t_prev = -kInf;
  while (next_line()) {
    if (trim(line).empty()) {
      if (blank_line == 0) blank_line = line_no;
      continue;
    }
    if (blank_line != 0)
      throw InputError(SourceLoc{file, blank_line, 1}, "empty line inside the data");
    const std::vector<Field> f = split_fields(line);
    if (f.size() != n_fields)
      throw InputError(SourceLoc{file, line_no, f.size() > n_fields ? f[n_fields].col : 1},
                       "row has " + std::to_string(f.size()) + " fields, the header has " +
                           std::to_string(n_fields));
    for (size_t c = 0; c < cols.size(); ++c) {
      const Field& fld = f[cols[c]];
      std::optional<double> v = parse_finite_double(fld.text);
      if (!v)
        throw InputError(SourceLoc{file, line_no, fld.col},
                         "'" + std::string(fld.text.substr(0, 40)) + "' in column '" +
                             layout.names[cols[c]] + "' is not a finite number");
      values[c].push_back(*v);
    }
    const double t = values[0].back();
    if (!(t > t_prev))
      throw InputError(
          SourceLoc{file, line_no, f[cols[0]].col},
          "t = " + fmt_double(t) + " does not increase (previous " + fmt_double(t_prev) + ")");
    t_prev = t;
  }

  const long N = static_cast<long>(values[0].size());
  IocData d;
  d.source = file;
  d.dof = n;
  d.t = Eigen::Map<const Vec>(values[0].data(), N);
  d.z.resize(N, 2 * n);
  d.u_h.resize(N, n);
  d.u_r.resize(N, n_ur);
  for (int k = 0; k < 2 * n; ++k) d.z.col(k) = Eigen::Map<const Vec>(values[1 + k].data(), N);
  for (int k = 0; k < n; ++k) d.u_h.col(k) = Eigen::Map<const Vec>(values[1 + 2 * n + k].data(), N);
  for (int k = 0; k < n_ur; ++k)
    d.u_r.col(k) = Eigen::Map<const Vec>(values[1 + 3 * n + k].data(), N);
  return d;
}

}  // namespace phrisim
