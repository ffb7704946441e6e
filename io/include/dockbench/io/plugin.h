// dockbench's plugins: shared objects loaded at run time, only by a run that
// needs them, so that what they link stays out of every other run's
// start-up (docs/benchmarks.md, "Start-up"): the image codecs
// (libdockbench_codecs.so, OpenCV's imgcodecs, which brings GDAL and its
// tree) and the video reader (libdockbench_video.so, FFmpeg's
// libraries).
#pragma once

#include <string>
#include <vector>

namespace dockbench::io {

// Each plugin exports `extern "C" const char* DockbenchPluginAbi()`.
constexpr const char* kPluginAbiSymbol = "DockbenchPluginAbi";

// The folders searched for a plugin, in order: $DOCKBENCH_PLUGIN_DIR, then,
// relative to the program or module holding this code, its own folder, the
// build tree's and the installed tree's lib/dockbench, then the configured
// install prefix's.
std::vector<std::string> PluginFolders();

// The plugin's exported `symbol`, the plugin loaded once and kept; nullptr
// and *error naming the plugin and where it was looked for. A plugin is
// taken only if its DockbenchPluginAbi() (kPluginAbiSymbol) names this
// build's plugin interface (CMakeLists.txt: a hash of the files defining
// it); another build's is passed over for the next folder, and named in
// *error when no folder has this build's.
void* PluginSymbol(const std::string& file_name, const char* symbol, std::string* error);

}  // namespace dockbench::io
