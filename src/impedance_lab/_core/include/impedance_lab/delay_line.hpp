// delay_line.py DelayLine: d samples of delay, primed with the first value.
#pragma once

#include <deque>

#include "impedance_lab/types.hpp"

namespace impedance_lab {

template <typename T>
class DelayLine {
 public:
  explicit DelayLine(int samples = 0) : samples_(samples) {}
  void reset() { line_.clear(); }
  T push(const T& value) {
    if (line_.empty()) line_.assign(static_cast<size_t>(samples_), value);
    line_.push_back(value);
    T out = line_.front();
    line_.pop_front();
    return out;
  }

 private:
  int samples_;
  std::deque<T> line_;
};

}  // namespace impedance_lab
