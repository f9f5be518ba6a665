#pragma once
// A one-line progress display on a terminal (stderr); silent when stderr is not a terminal.

#include <string>

namespace sss::app {

class Progress {
 public:
  Progress();
  ~Progress();
  // Shows "stage  42%"; fraction in [0, 1].
  void Update(const std::string& stage, double fraction);
  // Clears the line.
  void Done();

 private:
  bool enabled_;
  bool shown_ = false;
};

}  // namespace sss::app
