// Which messages of a stream of one kind get reported: the first, then at most one per period,
// with the number held back in between. One per stage instance (RefusalLog, LogThrottle), so that
// several instances in one process do not silence each other. Not thread-safe: the owners lock.
#pragma once

#include <map>
#include <string>

namespace rgbd_people_tracking
{
template <typename Kind = std::string>
class KindThrottle
{
public:
  // Whether a message of `kind` at `now` (s) is reported; `suppressed` gets the number of that kind
  // held back since the last one reported. A clock going backwards reports at once.
  bool allow(const Kind& kind, double period, double now, long* suppressed = nullptr)
  {
    State& state = kinds_[kind];
    if (state.reported && now - state.last < period && now >= state.last)
    {
      ++state.suppressed;
      return false;
    }
    if (suppressed)
      *suppressed = state.suppressed;
    state.reported = true;
    state.last = now;
    state.suppressed = 0;
    return true;
  }

private:
  struct State
  {
    double last = 0.0;
    bool reported = false;
    long suppressed = 0;
  };
  std::map<Kind, State> kinds_;
};
}  // namespace rgbd_people_tracking
