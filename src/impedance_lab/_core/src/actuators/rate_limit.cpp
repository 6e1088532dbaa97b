#include "impedance_lab/actuators/rate_limit.hpp"

namespace impedance_lab {

RateLimit::RateLimit(const RateLimitOptions& options) : o_(options) {}

void RateLimit::reset() { started_ = false; }

Vec RateLimit::apply(const Vec& tau) {
  require(tau.size() == o_.rate.size(), "rate limit needs one rate per joint");
  if (!started_) {
    last_ = tau;
    started_ = true;
  } else {
    const Vec step = o_.rate * o_.dt;
    last_ = last_ + (tau - last_).cwiseMax(-step).cwiseMin(step);
  }
  return last_;
}

}  // namespace impedance_lab
