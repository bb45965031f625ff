#include "model/trace/timeline.h"

#include <algorithm>

namespace plensim::trace {

void timeline::push(change c) {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  c.t = std::max(c.t, now);
  c.order = next_order_++;
  pending_.push(c);
  // An earlier notification overrides a later pending one; a later one leaves an earlier in place.
  due_.notify(c.t - now);
}

void timeline::apply() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  while (!pending_.empty() && pending_.top().t <= now) {
    const change c = pending_.top();
    pending_.pop();
    int& v = values_[c.channel];
    switch (c.what) {
      case kind::add: v += c.value; break;
      case kind::set:
        v = c.value;
        tags_[c.channel] = c.tag;
        break;
      case kind::reset:
        if (tags_[c.channel] == c.tag) v = c.value;
        break;
    }
  }
  if (!pending_.empty()) due_.notify(pending_.top().t - now);
}

}  // namespace plensim::trace
