// A plugin for PluginTest: built as this build's (its interface hash) into
// the test program's folder, and as another build's into stale/.
extern "C" __attribute__((visibility("default"))) const char* DockbenchPluginAbi() {
  return TEST_PLUGIN_ABI;
}
extern "C" __attribute__((visibility("default"))) int DockbenchTestValue() {
  return TEST_PLUGIN_VALUE;
}
