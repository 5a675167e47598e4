// Progress bar / log lines of long runs (progress.h).
#include "report/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace bridgenav::report {
namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Progress::Options TerminalOptions(FILE* out) {
  Progress::Options o;
  o.terminal = out != nullptr && isatty(fileno(out)) == 1;
  return o;
}

}  // namespace

Progress::Progress(std::string what, double total, FILE* out)
    : Progress(std::move(what), total, out, TerminalOptions(out), &SteadySeconds) {}

Progress::Progress(std::string what, double total, FILE* out, const Options& options,
                   std::function<double()> clock)
    : what_(std::move(what)),
      total_(total > 0 ? total : 1.0),
      out_(out),
      options_(options),
      clock_(std::move(clock)),
      t_start_(clock_()) {}

Progress::~Progress() { Finish(); }

std::string Progress::FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "-:--";
  const long long s = std::llround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld", s / 60, s % 60);
  }
  return buf;
}

std::string Progress::Line(const std::string& what, double done, double total,
                           double elapsed_s, const std::string& note, bool bar, int bar_width) {
  const double f = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  const double eta = done > 0 ? elapsed_s * (total - done) / done : NAN;
  char pct[16];
  std::snprintf(pct, sizeof(pct), "%3.0f%%", 100.0 * f);
  std::string s = what;
  if (bar) {
    const int filled = static_cast<int>(std::floor(f * bar_width + 1e-9));
    s += " [" + std::string(static_cast<size_t>(filled), '#') +
         std::string(static_cast<size_t>(bar_width - filled), '.') + "] " + pct;
  } else {
    char counts[64];
    std::snprintf(counts, sizeof(counts), " (%.6g/%.6g)", done, total);
    s += std::string(": ") + pct + counts + ",";
  }
  s += " " + FormatDuration(elapsed_s) + " elapsed, ETA " + FormatDuration(eta);
  if (!note.empty()) s += " " + note;
  return s;
}

void Progress::Emit(const std::string& note, bool final_line) {
  if (out_ == nullptr) return;
  const double now = clock_();
  const double elapsed = now - t_start_;
  if (options_.terminal) {
    if (!final_line && now - t_last_emit_ < options_.redraw_interval_s) return;
    std::string line = Line(what_, done_, total_, elapsed, note, true, options_.bar_width);
    // Pad to clear a longer previous line; "\r" back to the start.
    if (line.size() < 100) line += std::string(100 - line.size(), ' ');
    std::fprintf(out_, "\r%s%s", line.c_str(), final_line ? "\n" : "");
  } else {
    if (final_line) {
      if (!printed_) return;  // a short run: no log lines at all
    } else if (now - t_start_ < options_.log_interval_s ||
               now - t_last_emit_ < options_.log_interval_s) {
      return;
    }
    std::fprintf(out_, "%s\n",
                 Line(what_, done_, total_, elapsed, note, false, options_.bar_width).c_str());
  }
  std::fflush(out_);
  t_last_emit_ = now;
  printed_ = true;
}

void Progress::Update(double done, const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  done_ = std::clamp(done, 0.0, total_);
  if (note != note_) note_ = note;
  Emit(note_, false);
}

void Progress::Step(const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  done_ = std::min(done_ + 1.0, total_);
  if (note != note_) note_ = note;
  Emit(note_, false);
}

void Progress::Message(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (out_ == nullptr) return;
  if (options_.terminal && printed_ && !finished_) {
    std::fprintf(out_, "\r%s\r", std::string(100, ' ').c_str());
  }
  std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
  if (options_.terminal && printed_ && !finished_) {
    t_last_emit_ = -1e300;  // redraw now
    Emit(note_, false);
  }
}

void Progress::Finish(const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  Emit(note, true);
}

}  // namespace bridgenav::report
