// Locating phrisim's data (models/, scenarios/) relative to the running binary, so the program
// works from any working directory, in the build tree and after `cmake --install`.
#pragma once
#include <filesystem>

namespace phrisim {

// Directory holding `models/` and `scenarios/`: <prefix>/share/phrisim next to an installed
// binary, else the source tree the build came from. Throws RunError when neither exists.
std::filesystem::path data_dir();
std::filesystem::path models_dir();

}  // namespace phrisim
