// Numbers written so that they read back to the same double (shortest round-trip form).
#pragma once
#include <string>

namespace phrisim {

// Shortest decimal that parses back to exactly `x`; "nan", "inf", "-inf" for non-finite values.
std::string fmt_double(double x);
// Appends fmt_double(x) to `out` without a temporary string.
void append_double(std::string& out, double x);

}  // namespace phrisim
