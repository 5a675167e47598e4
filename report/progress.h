// Progress of long runs (`compare`, `identify` on hours of data, `run`) on
// stderr: on a terminal a bar redrawn in place with the elapsed time and
// the ETA; otherwise (a log file, CI) a plain line at most every
// log_interval_s, and none at all for a run shorter than that, so short
// runs and scripted output stay as they were. Thread-safe (compare's
// workers report from their threads). The ETA is linear in the work done:
// elapsed x (total - done) / done.
#ifndef BRIDGENAV_REPORT_PROGRESS_H_
#define BRIDGENAV_REPORT_PROGRESS_H_

#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

namespace bridgenav::report {

class Progress {
 public:
  struct Options {
    bool terminal = false;          // bar on a terminal, else log lines
    double log_interval_s = 10.0;   // log lines: at most one per interval
    double redraw_interval_s = 0.1; // bar: at most one redraw per interval
    int bar_width = 28;
  };
  // Progress of `what` over `total` units (> 0) to `out`; terminal when
  // `out` is a tty (isatty), with the steady clock.
  Progress(std::string what, double total, FILE* out = stderr);
  // For tests: explicit options and clock (seconds).
  Progress(std::string what, double total, FILE* out, const Options& options,
           std::function<double()> clock);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` units so far (clamped to [0, total]); `note` is shown after the
  // numbers (e.g. the seed or the stage).
  void Update(double done, const std::string& note = "");
  // Adds one unit.
  void Step(const std::string& note = "");
  // A line of its own (e.g. a per-seed summary) on `out`: on a terminal
  // the bar is cleared first and redrawn below it.
  void Message(const std::string& line);
  // Ends the bar (a newline on a terminal; a last log line only if a line
  // was printed before). Called by the destructor if not called.
  void Finish(const std::string& note = "");

  // "0:07", "1:05:09": seconds as [h:]mm:ss.
  static std::string FormatDuration(double seconds);
  // The text of one report: "what [#####.....]  42% 0:12 elapsed, ETA 0:17
  // note" (bar) or "what: 42% (21/50), 0:12 elapsed, ETA 0:17 note".
  static std::string Line(const std::string& what, double done, double total, double elapsed_s,
                          const std::string& note, bool bar, int bar_width);

 private:
  void Emit(const std::string& note, bool final_line);
  std::string note_;  // of the last Update / Step
  std::string what_;
  double total_;
  FILE* out_;
  Options options_;
  std::function<double()> clock_;
  double t_start_;
  double t_last_emit_ = -1e300;
  double done_ = 0.0;
  bool printed_ = false;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_PROGRESS_H_
