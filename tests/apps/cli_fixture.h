// The fixture of the command-line tests (cli_*_test.cpp): a scratch folder
// per test, and the shape of a bad-input case. One class for all of them:
// GoogleTest requires one fixture type per test suite.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dockbench {

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("dockbench_cli_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir;
};

struct BadCase {
  std::vector<std::string> args;
  std::string expected;
};

}  // namespace dockbench
