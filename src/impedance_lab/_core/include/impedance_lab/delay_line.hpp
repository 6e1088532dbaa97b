// delay_line.py DelayLine: d samples of delay, primed with the first value.
#pragma once

#include <deque>

#include "impedance_lab/state.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

template <typename T>
class DelayLine {
 public:
  explicit DelayLine(int samples = 0) : samples_(samples) {}
  void reset() { line_.clear(); }
  // delay_line.py state_fields: the flag, then the d values waiting, oldest first (none for
  // d = 0); `width` entries each.
  void write_state(StateOut& out, Eigen::Index width) const {
    if (samples_ == 0) return;
    out.flag(!line_.empty());
    if (line_.empty()) out.zeros(samples_ * width);
    for (const T& value : line_) out.put(value);
  }
  void read_state(StateIn& in, Eigen::Index width) {
    if (samples_ == 0) return;
    const bool held = in.flag();
    line_.clear();
    for (int i = 0; i < samples_; ++i) {
      T value = in.vec(width);
      if (held) line_.push_back(value);
    }
  }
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
