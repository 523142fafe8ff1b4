#include "common/paths.h"

#include <unistd.h>

#include <array>
#include <system_error>

#include "common/error.h"

namespace phrisim {
namespace fs = std::filesystem;

namespace {
fs::path self_exe() {
  std::array<char, 4096> buf{};
  ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  return fs::path(std::string(buf.data(), static_cast<size_t>(n)));
}
}  // namespace

fs::path data_dir() {
  std::error_code ec;
  const fs::path exe = self_exe();
  if (!exe.empty()) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "phrisim";
    if (fs::is_directory(installed / "models", ec)) return installed;
  }
  const fs::path source(PHRISIM_DATA_SOURCE_DIR);
  if (fs::is_directory(source / "models", ec)) return source;
  const fs::path install(PHRISIM_DATA_INSTALL_DIR);
  if (fs::is_directory(install / "models", ec)) return install;
  throw RunError("cannot find phrisim's data directory (looked beside " + exe.string() + ", in " +
                 source.string() + " and " + install.string() + ")");
}

fs::path models_dir() { return data_dir() / "models"; }

std::ifstream open_input_file(const std::filesystem::path& path, const std::string& kind,
                              const std::string& what) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(SourceLoc{file, 0, 0}, "is a directory, not a " + kind);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLoc{file, 0, 0}, "cannot open the " + what);
  return in;
}

}  // namespace phrisim
