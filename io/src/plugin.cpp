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
  static std::mutex mutex;
  static std::map<std::string, void*> loaded;  // file name -> handle (nullptr: failed)
  static std::map<std::string, std::string> why_not;
  std::lock_guard<std::mutex> lock(mutex);
  if (!loaded.count(file_name)) {
    void* handle = nullptr;
    std::string why;
    for (const auto& folder : PluginFolders()) {
      const fs::path path = fs::path(folder) / file_name;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) continue;
      handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle) break;
      why = path.string() + ": " + ::dlerror();
    }
    if (!handle && why.empty())
      why = "not found (looked in " + PluginFolders().front() +
            " and beside the program; DOCKBENCH_PLUGIN_DIR names another folder)";
    loaded[file_name] = handle;
    why_not[file_name] = why;
  }
  void* handle = loaded[file_name];
  void* found = handle ? ::dlsym(handle, symbol) : nullptr;
  if (!found && error)
    *error = file_name + ": " +
             (handle ? std::string("no ") + symbol + " in it" : why_not[file_name]);
  return found;
}

}  // namespace dockbench::io
