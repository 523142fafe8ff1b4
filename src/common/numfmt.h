// Numbers written so that they read back to the same double (shortest round-trip form).
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "common/types.h"

namespace phrisim {

// Shortest decimal that parses back to exactly `x`; "nan", "inf", "-inf" for non-finite values.
std::string fmt_double(double x);
// Appends fmt_double(x) to `out` without a temporary string.
void append_double(std::string& out, double x);
// The YAML spelling: fmt_double, with .nan, .inf and -.inf for non-finite values.
std::string yaml_number(double x);
// Three significant digits ("%.3g"), for messages.
std::string fmt_short(double x);
// Six significant digits ("%.6g"): numbers for people to read (report.md, index.csv's metric
// columns); trajectory.csv and summary.json keep fmt_double's round-trip precision.
std::string fmt_readable(double x);
// "ROWSxCOLS", for messages about sizes.
std::string dims(Eigen::Index rows, Eigen::Index cols);
inline std::string dims(const Mat& m) { return dims(m.rows(), m.cols()); }

// A finite double written as the whole of `s` (an optional leading '+'; no spaces, no "inf",
// "nan" or hex); nullopt otherwise, and for values out of range.
std::optional<double> parse_finite_double(std::string_view s);

}  // namespace phrisim
