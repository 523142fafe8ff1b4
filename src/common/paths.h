// Locating phrisim's data (models/, scenarios/) relative to the running binary, so the program
// works from any working directory, in the build tree and after `cmake --install`.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

namespace phrisim {

// Directory holding `models/` and `scenarios/`: <prefix>/share/phrisim next to an installed
// binary, else the source tree the build came from. Throws RunError when neither exists.
std::filesystem::path data_dir();
std::filesystem::path models_dir();

// `path` opened for binary reading. Throws InputError "PATH: error: is a directory, not a
// KIND" or "PATH: error: cannot open the WHAT".
std::ifstream open_input_file(const std::filesystem::path& path, const std::string& kind,
                              const std::string& what);

}  // namespace phrisim
