// Progress reporting on stderr for long runs: a bar with an estimate of the time left.
#pragma once

#include <chrono>
#include <string>

namespace phigamma {

/// Prints "label [####....] done/total  extra  ETA mm:ss" to stderr at most every `interval`
/// seconds (in place on a terminal, one line per update otherwise, so CI logs stay readable).
class Progress {
 public:
  Progress(std::string label, long total, double interval_seconds = 1.0);
  /// Report that `done` of `total` units are finished; `extra` is shown after the counts.
  void update(long done, const std::string& extra = "");
  /// Final line (always printed).
  void finish(const std::string& extra = "");
  void set_total(long total) { m_total = total; }

 private:
  void print(long done, const std::string& extra, bool final);
  std::string m_label;
  long m_total;
  double m_interval;
  bool m_tty;
  std::chrono::steady_clock::time_point m_start, m_last;
  long m_first_done = -1;
};

}  // namespace phigamma
