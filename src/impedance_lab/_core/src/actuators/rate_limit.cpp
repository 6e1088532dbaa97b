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

Vec RateLimit::state(int nv) const {  // rate_limit.py state_fields: the flag, the last torque
  StateOut out;
  out.maybe(started_, last_, nv);
  return out.vector();
}

void RateLimit::set_state(const Vec& z, int nv) {
  StateIn in(z);
  started_ = in.flag();
  last_ = in.vec(nv);
  in.done();
}

}  // namespace impedance_lab
