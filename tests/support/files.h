#pragma once
// File helpers for the tests: read a whole file, and a fresh scratch folder per test.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gearsim::testing {

/// The whole file as bytes; empty if it cannot be read (the caller's assertion then says why).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// How many times `what` occurs in `text` (overlaps counted).
inline std::size_t Occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

/// A new, empty folder of this test's own under the system's temporary folder, named after the
/// test (gearsim_<suite>_<test>_XXXXXX), so tests never share a path and parallel runs never
/// collide. Removed at the end of the test unless it failed, when its path is printed instead.
class ScratchDir {
 public:
  ScratchDir() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "gearsim_";
    if (test) name += std::string(test->test_suite_name()) + "_" + test->name() + "_";
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterized tests
    }
    std::string pattern = (std::filesystem::temp_directory_path() / (name + "XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure()) {
      std::printf("scratch folder kept: %s\n", path_.c_str());
    } else {
      std::error_code ignored;
      std::filesystem::remove_all(path_, ignored);
    }
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& child) const { return path_ / child; }

 private:
  std::filesystem::path path_;
};

}  // namespace gearsim::testing
