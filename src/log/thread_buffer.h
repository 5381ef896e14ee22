// A single-producer single-consumer byte ring: one per producer thread of a Writer. The producer
// (the owning thread) appends records and publishes them with a release store of head_; the writer's
// background thread copies out everything up to head_ and frees it with a release store of tail_.
// head_ and tail_ count bytes ever written/read, so wrap-around needs no flag. Internal to cramq_log.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

namespace cramq::log::detail {

class ThreadBuffer {
 public:
  // `capacity` must be a power of two.
  explicit ThreadBuffer(std::size_t capacity)
      : data_(new std::uint8_t[capacity]), capacity_(capacity), mask_(capacity - 1) {}

  std::size_t capacity() const { return capacity_; }

  // --- producer side (the owning thread only) ---
  // Free bytes as far as the producer knows; refreshes its view of tail_ when `need` does not fit.
  bool has_room(std::size_t need) {
    if (capacity_ - (head_local_ - cached_tail_) >= need) return true;
    cached_tail_ = tail_.load(std::memory_order_acquire);
    return capacity_ - (head_local_ - cached_tail_) >= need;
  }
  // Copies bytes at the producer's write position (not yet visible to the consumer).
  void put(const void* src, std::size_t n) {
    std::size_t at = head_local_ & mask_;
    std::size_t first = n < capacity_ - at ? n : capacity_ - at;
    std::memcpy(data_.get() + at, src, first);
    if (first < n) std::memcpy(data_.get(), static_cast<const std::uint8_t*>(src) + first, n - first);
    head_local_ += n;
  }
  // Makes everything put() so far visible to the consumer. Returns the bytes now in use, as the
  // producer last saw tail_ (an upper bound).
  std::size_t publish() {
    head_.store(head_local_, std::memory_order_release);
    return head_local_ - cached_tail_;
  }
  // Refreshes the producer's view of tail_; returns the bytes in use.
  std::size_t used_refreshed() {
    cached_tail_ = tail_.load(std::memory_order_acquire);
    return head_local_ - cached_tail_;
  }

  // --- consumer side (the background thread only) ---
  // Appends every published byte to `out` and frees it in the ring. Returns the bytes moved.
  std::size_t drain(std::vector<std::uint8_t>& out) {
    std::uint64_t head = head_.load(std::memory_order_acquire);
    std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    std::size_t n = static_cast<std::size_t>(head - tail);
    if (n == 0) return 0;
    std::size_t at = tail & mask_;
    std::size_t first = n < capacity_ - at ? n : capacity_ - at;
    out.insert(out.end(), data_.get() + at, data_.get() + at + first);
    if (first < n) out.insert(out.end(), data_.get(), data_.get() + (n - first));
    tail_.store(head, std::memory_order_release);
    return n;
  }

 private:
  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t capacity_;
  std::size_t mask_;
  // Producer-owned cache line.
  alignas(64) std::uint64_t head_local_ = 0;
  std::uint64_t cached_tail_ = 0;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

}  // namespace cramq::log::detail
