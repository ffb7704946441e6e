// io::PluginSymbol takes only a plugin built with this build's interface: a
// stale one (another build's, left in a folder searched first) is passed
// over for the next folder's, and named when it is the only one. A stale
// video plugin in the build tree's program folder had been called through
// a vtable it did not have: a crash on the first frame.
#include "dockbench/io/plugin.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace dockbench::io {
namespace {

TEST(Plugins, AnotherBuildsPluginIsPassedOverAndNamed) {
  ::setenv("DOCKBENCH_PLUGIN_DIR", TEST_STALE_PLUGIN_DIR, 1);
  std::string error;
  // stale/ is searched first and has another build's; the program's own
  // folder has this build's.
  const auto value = reinterpret_cast<int (*)()>(
      PluginSymbol("libdockbench_test_plugin.so", "DockbenchTestValue", &error));
  ::unsetenv("DOCKBENCH_PLUGIN_DIR");
  ASSERT_NE(value, nullptr) << error;
  EXPECT_EQ(value(), 42);
  ::setenv("DOCKBENCH_PLUGIN_DIR", TEST_STALE_PLUGIN_DIR, 1);
  const void* none =
      PluginSymbol("libdockbench_stale_only.so", "DockbenchTestValue", &error);
  ::unsetenv("DOCKBENCH_PLUGIN_DIR");
  EXPECT_EQ(none, nullptr);
  EXPECT_NE(error.find("libdockbench_stale_only.so: built for another dockbench"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace dockbench::io
