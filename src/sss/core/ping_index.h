#pragma once
// A ping of per-swath data (a survey's swaths, per-swath trajectories).

namespace sss {

// Swath index and ping index within that swath; -1, -1 when there is none.
struct PingIndex {
  int swath = -1;
  int ping = -1;

  bool Valid() const { return swath >= 0 && ping >= 0; }
};

}  // namespace sss
