// Progress bar on stderr.
#include "io/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace phigamma {

Progress::Progress(std::string label, long total, double interval)
    : m_label(std::move(label)), m_total(total), m_interval(interval), m_tty(isatty(2) != 0) {
  m_start = m_last = std::chrono::steady_clock::now();
}

void Progress::update(long done, const std::string& extra) {
  if (m_first_done < 0) m_first_done = done;  // resumed runs: estimate from this session's rate
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - m_last).count() < m_interval) return;
  m_last = now;
  print(done, extra, false);
}

void Progress::finish(const std::string& extra) { print(m_total, extra, true); }

void Progress::print(long done, const std::string& extra, bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const int width = 24;
  const double frac = m_total > 0 ? static_cast<double>(done) / m_total : 1.0;
  std::string bar(width, '.');
  for (int k = 0; k < static_cast<int>(frac * width + 1e-9) && k < width; ++k) bar[k] = '#';
  char eta[32] = "--:--";
  const long done_here = done - std::max(m_first_done, 0L);
  if (final) {
    std::snprintf(eta, sizeof eta, "%ld:%02ld", static_cast<long>(elapsed) / 60, static_cast<long>(elapsed) % 60);
  } else if (done_here > 0 && m_total > done) {
    const double left = elapsed / done_here * (m_total - done);
    std::snprintf(eta, sizeof eta, "%ld:%02ld", static_cast<long>(left) / 60, static_cast<long>(left) % 60);
  }
  std::fprintf(stderr, "%s%s [%s] %ld/%ld %s %s %s%s", m_tty ? "\r" : "", m_label.c_str(), bar.c_str(), done,
               m_total, extra.c_str(), final ? "took" : "ETA", eta, (m_tty && !final) ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace phigamma
