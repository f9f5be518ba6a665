#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace sss::app {

Progress::Progress() : enabled_(isatty(STDERR_FILENO) == 1) {}
Progress::~Progress() { Done(); }

void Progress::Update(const std::string& stage, double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(fraction * 100.0 + 0.5);
  const int filled = percent / 5;
  std::fprintf(stderr, "\r  [%-20.*s] %3d%%  %-24s", filled, "####################", percent,
               stage.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void Progress::Done() {
  if (!enabled_ || !shown_) return;
  std::fprintf(stderr, "\r%70s\r", "");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace sss::app
