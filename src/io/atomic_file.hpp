// Atomic output files: write to a temporary name in the same directory, rename when complete.
#pragma once

#include <string>

namespace phigamma {

/// One output file written atomically: write everything to temp_path(), then commit(), which
/// renames it to the final path (rename within one directory is atomic on POSIX file systems).
/// If the object is destroyed without commit() - an exception, a failed run - the temporary file
/// is deleted and any existing file at the final path is left untouched.
///
///   AtomicOutput out(path);
///   write_everything(out.temp_path());  // files must be closed before commit
///   out.commit();
class AtomicOutput {
 public:
  /// Throws std::runtime_error if the directory of final_path does not exist.
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  /// The path the file will have after commit().
  const std::string& final_path() const { return m_final; }
  /// Temporary name in the same directory: final + ".tmp." + pid + "." + counter.
  const std::string& temp_path() const { return m_temp; }
  /// True once commit() has succeeded.
  bool is_committed() const { return m_committed; }

  /// Rename the temporary file to the final path (replacing an existing file). Throws
  /// std::runtime_error if the temporary file is missing or the rename fails, and
  /// std::logic_error if called twice.
  void commit();

 private:
  std::string m_final;
  std::string m_temp;
  bool m_committed = false;
};

}  // namespace phigamma
