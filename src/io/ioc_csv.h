// The IOC data reader: the columns of trajectory.csv that inverse optimal control uses.
#pragma once
#include <filesystem>

#include "human_models/ioc.h"

namespace phrisim {

// Reads t, x_*, v_*, uh_* and (if all present) ur_* by header name; other columns are ignored.
// Throws InputError "FILE:LINE:COL: error: ..." for a missing/duplicate column, a row with the
// wrong number of fields, a malformed or non-finite number, or t not strictly increasing.
IocData read_ioc_csv(const std::filesystem::path& csv);

}  // namespace phrisim
