#include "dockbench/io/plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

namespace dockbench::io {
namespace fs = std::filesystem;

std::vector<std::string> PluginFolders() {
  std::vector<std::string> folders;
  if (const char* dir = std::getenv("DOCKBENCH_PLUGIN_DIR"); dir && *dir)
    folders.emplace_back(dir);
  // The object (executable, Python module, test program) this code is in.
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&PluginFolders), &info) && info.dli_fname) {
    std::error_code ec;
    fs::path self = fs::canonical(info.dli_fname, ec);
    if (ec) self = info.dli_fname;
    const fs::path here = self.parent_path();
    for (const fs::path& relative :
         {fs::path("."), fs::path("..") / DOCKBENCH_INSTALL_LIBDIR / "dockbench",
          fs::path("..") / "lib" / "dockbench", fs::path("../..") / "lib" / "dockbench",
          fs::path(DOCKBENCH_PYTHON_TO_PLUGINS)})
      folders.push_back((here / relative).lexically_normal().string());
  }
  folders.emplace_back(DOCKBENCH_INSTALLED_PLUGINS);
  return folders;
}

void* PluginSymbol(const std::string& file_name, const char* symbol, std::string* error) {
  struct Plugin {
    void* handle = nullptr;  // nullptr: not loaded, `why` says why
    std::string why;
  };
  static std::mutex mutex;
  static std::map<std::string, Plugin> plugins;  // by file name, loaded once
  std::lock_guard<std::mutex> lock(mutex);
  auto [it, first] = plugins.try_emplace(file_name);
  Plugin& plugin = it->second;
  if (first) {
    std::string looked_in;
    for (const auto& folder : PluginFolders()) {
      const fs::path path = fs::path(folder) / file_name;
      looked_in += (looked_in.empty() ? "" : ", ") + folder;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) continue;
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        plugin.why = path.string() + ": " + ::dlerror();
        continue;
      }
      const auto abi =
          reinterpret_cast<const char* (*)()>(::dlsym(handle, kPluginAbiSymbol));
      const std::string theirs = abi ? abi() : "none";
      if (theirs == DOCKBENCH_PLUGIN_ABI) {
        plugin.handle = handle;
        break;
      }
      // Left loaded: unloading what its libraries set up is not safe.
      plugin.why = path.string() + ": built for another dockbench (plugin interface " +
                   theirs + ", this one's " + DOCKBENCH_PLUGIN_ABI + ")";
    }
    if (!plugin.handle && plugin.why.empty())
      plugin.why =
          "not found in " + looked_in + " (DOCKBENCH_PLUGIN_DIR names another folder)";
  }
  void* found = plugin.handle ? ::dlsym(plugin.handle, symbol) : nullptr;
  if (!found && error)
    *error = file_name + ": " +
             (plugin.handle ? std::string("no ") + symbol + " in it" : plugin.why);
  return found;
}

}  // namespace dockbench::io
