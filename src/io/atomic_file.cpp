// Atomic output files: write to a temporary name in the same directory, rename when complete.
#include "io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace phigamma {

namespace fs = std::filesystem;

namespace {
// Distinguishes several outputs to the same path from one process (e.g. from threads).
std::atomic<unsigned long> g_counter{0};
}  // namespace

AtomicOutput::AtomicOutput(std::string final_path) : m_final(std::move(final_path)) {
  if (m_final.empty()) throw std::runtime_error("cannot write a file with an empty name");
  const fs::path dir = fs::path(m_final).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw std::runtime_error("cannot write '" + m_final + "': directory '" + dir.string() +
                             "' does not exist");
  }
  m_temp = m_final + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
}

AtomicOutput::~AtomicOutput() {
  if (m_committed) return;
  std::error_code ec;  // a destructor must not throw; a leftover temp name is harmless
  fs::remove(m_temp, ec);
}

void AtomicOutput::commit() {
  if (m_committed) throw std::logic_error("'" + m_final + "' was already committed");
  std::error_code ec;
  if (!fs::exists(m_temp, ec)) {
    throw std::runtime_error("cannot commit '" + m_final + "': temporary file '" + m_temp +
                             "' was never written");
  }
  fs::rename(m_temp, m_final, ec);
  if (ec) {
    throw std::runtime_error("cannot rename '" + m_temp + "' to '" + m_final +
                             "': " + ec.message());
  }
  m_committed = true;
}

}  // namespace phigamma
