// Shared helpers of the io tests: a scratch directory per test and checks of error messages.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace phigamma::test {

/// A fresh directory under the system temp dir, removed with everything in it on destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    m_path = std::filesystem::temp_directory_path() /
             ("phigamma-io-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(m_path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(m_path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return m_path; }
  /// Path of a file called `name` inside the directory.
  std::string file(const std::string& name) const { return (m_path / name).string(); }
  /// Number of entries in the directory (to catch stray temporary files).
  int n_entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(m_path)) ++n;
    return n;
  }

 private:
  std::filesystem::path m_path;
};

/// Write `text` to a plain file.
inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

/// Contents of a plain file ("" if missing).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The message of the std::runtime_error that f throws; fails the test if it throws nothing.
template <class F>
std::string runtime_error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a std::runtime_error";
  return "";
}

/// Success if `text` contains `fragment`.
inline ::testing::AssertionResult contains(const std::string& text, const std::string& fragment) {
  if (text.find(fragment) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << fragment << "'";
}

}  // namespace phigamma::test
