#pragma once
// A frontend's per-frame results (features, pyramids) by frame_id, shared by prepare(), which a
// pipelined host runs on its projecting thread, and match(). It holds what the next match()
// can use: the reference frame (the last match's prev: with keyframes it stays prev for many
// calls), the last cur (the next keyframe, or the next prev without keyframes) and up to
// `ahead` frames prepared ahead, oldest evicted first. Anything else is recomputed on demand,
// so the cache changes speed only, never a result.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <utility>

#include "frame_input.hpp"

namespace lvo::image {

/// Entry needs `uint64_t id; int width, height;` (the frame it was made from).
template <class Entry>
class FrameCache {
 public:
  using Ptr = std::shared_ptr<const Entry>;

  explicit FrameCache(size_t ahead = 4) : ahead_capacity_(ahead) {}
  // A move happens only while the owner is built, before any other thread can see it.
  FrameCache(FrameCache&& o) noexcept : ahead_capacity_(o.ahead_capacity_) { take(o); }
  FrameCache& operator=(FrameCache&& o) noexcept {
    ahead_capacity_ = o.ahead_capacity_;
    take(o);
    return *this;
  }

  /// The entry of `frame`: cached, else made by `compute(frame)` (which returns an Entry). Computes
  /// are serialized (the algorithms reuse buffers); `*computed` says whether this call made it.
  template <class Compute>
  Ptr get(const FrameImage& frame, Compute&& compute, bool* computed = nullptr) {
    return get_if(frame, [](const Entry&) { return true; }, compute, computed);
  }
  /// The same, counting a cached entry only if `usable(entry)` (e.g. a pyramid deep enough).
  template <class Usable, class Compute>
  Ptr get_if(const FrameImage& frame, Usable&& usable, Compute&& compute, bool* computed = nullptr) {
    if (computed) *computed = false;
    if (Ptr hit = find(frame); hit && usable(*hit)) return hit;
    const std::lock_guard<std::mutex> compute_lock(compute_mutex_);
    if (Ptr hit = find(frame); hit && usable(*hit)) return hit;  // prepared by the other thread meanwhile
    Ptr made = std::make_shared<const Entry>(compute(frame));
    if (computed) *computed = true;
    return made;
  }

  /// Makes (if needed) and keeps the entry of a frame that a later match() will use.
  template <class Usable, class Compute>
  void prepare(const FrameImage& frame, Usable&& usable, Compute&& compute) {
    bool computed = false;
    Ptr e = get_if(frame, usable, compute, &computed);
    if (!computed) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    std::erase_if(ahead_, [&](const Ptr& old) { return old->id == e->id; });  // a shallower one
    ahead_.push_back(std::move(e));
    while (ahead_.size() > ahead_capacity_) ahead_.pop_front();
  }
  template <class Compute>
  void prepare(const FrameImage& frame, Compute&& compute) {
    prepare(frame, [](const Entry&) { return true; }, compute);
  }

  /// After a match: keep `reference` and `cur` (either may be null) for the next calls.
  void keep(Ptr reference, Ptr cur) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::erase_if(ahead_, [&](const Ptr& e) { return (reference && e->id == reference->id) || (cur && e->id == cur->id); });
    reference_ = std::move(reference);
    cur_ = std::move(cur);
  }

  void clear() {
    const std::lock_guard<std::mutex> lock(mutex_);
    ahead_.clear();
    reference_.reset();
    cur_.reset();
  }

  /// Entries held (the two roles may share one).
  size_t size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return ahead_.size() + (reference_ ? 1 : 0) + (cur_ && cur_ != reference_ ? 1 : 0);
  }

 private:
  static bool same_frame(const Ptr& e, const FrameImage& f) {
    return e && e->id == f.id && e->width == f.image.cols && e->height == f.image.rows;
  }
  Ptr find(const FrameImage& f) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (same_frame(reference_, f)) return reference_;
    if (same_frame(cur_, f)) return cur_;
    for (const Ptr& e : ahead_)
      if (same_frame(e, f)) return e;
    return nullptr;
  }
  void take(FrameCache& o) {
    ahead_ = std::move(o.ahead_);
    reference_ = std::move(o.reference_);
    cur_ = std::move(o.cur_);
  }

  size_t ahead_capacity_;
  mutable std::mutex mutex_;    // the entries below
  std::mutex compute_mutex_;    // one compute at a time
  std::deque<Ptr> ahead_;
  Ptr reference_, cur_;
};

}  // namespace lvo::image
