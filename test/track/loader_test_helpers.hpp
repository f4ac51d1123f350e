#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "rail_planner/common/config_error.hpp"

namespace rail_planner::test {

/// Runs `parse` and returns the ConfigError it throws; fails the test when it
/// throws nothing or something else.
template <typename Parse>
common::ConfigError configErrorOf(Parse&& parse) {
  try {
    std::forward<Parse>(parse)();
  } catch (const common::ConfigError& error) {
    return error;
  } catch (const std::exception& error) {
    ADD_FAILURE() << "expected a ConfigError, got another exception: " << error.what();
    return common::ConfigError("<none>", "", 0, 0, "wrong exception");
  }
  ADD_FAILURE() << "expected a ConfigError, nothing was thrown";
  return common::ConfigError("<none>", "", 0, 0, "nothing thrown");
}

/// EXPECTs that `error` names `file` and has a problem at `key_path` on
/// `line` (1-based; 0 = unknown) whose message contains `text`, and that its
/// what() shows that problem as "file:line:...: key_path: ...".
inline void expectProblem(const common::ConfigError& error, const std::string& file,
                          const std::string& key_path, int line, const std::string& text) {
  EXPECT_EQ(error.file(), file);
  const std::string what = error.what();
  for (const common::ConfigProblem& problem : error.problems()) {
    if (problem.key_path != key_path || problem.message.find(text) == std::string::npos) continue;
    EXPECT_EQ(problem.line, line) << "problem: " << problem.message << "\nall:\n" << what;
    const std::string shown = common::ConfigError::format(file, problem);
    EXPECT_NE(what.find(shown), std::string::npos) << what;
    const std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ":" : file + ":";
    EXPECT_EQ(shown.rfind(prefix, 0), 0u) << shown;
    if (!key_path.empty()) {
      EXPECT_NE(shown.find(" " + key_path + ": "), std::string::npos) << shown;
    }
    return;
  }
  ADD_FAILURE() << "no problem at key '" << key_path << "' containing '" << text
                << "'; the error was:\n"
                << what;
}

/// A file in a fresh temporary directory, removed with the object.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& contents) {
    // ctest runs tests in parallel processes: the pid keeps directories apart.
    static int counter = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("rail_planner_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / name).string();
    std::ofstream(path_, std::ios::binary) << contents;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

}  // namespace rail_planner::test
