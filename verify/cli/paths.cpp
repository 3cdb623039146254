#include "mfv/cli/options.hpp"

#include <filesystem>

namespace mfv::cli {

namespace {
namespace fs = std::filesystem;

/// The installation prefix when this mfverify runs from an installation (PREFIX/bin/mfverify
/// with PREFIX/share/mfverify next to it); empty in the build tree.
fs::path installed_prefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path prefix = exe.parent_path().parent_path();
  if (fs::exists(prefix / MFV_INSTALL_DATADIR / "verify" / "suites" / "default.toml", ec)) return prefix;
  return {};
}
}  // namespace

std::string data_path(const std::string& relative) {
  const auto prefix = installed_prefix();
  if (!prefix.empty()) return (prefix / MFV_INSTALL_DATADIR / relative).string();
  return std::string(MFV_SOURCE_DIR) + "/" + relative;
}

std::string mutants_plugin_path() {
  const auto prefix = installed_prefix();
  if (!prefix.empty()) return (prefix / MFV_INSTALL_PLUGINDIR / fs::path(MFV_MUTANTS_PLUGIN).filename()).string();
  return MFV_MUTANTS_PLUGIN;
}

}  // namespace mfv::cli
