// spsc_queue.hpp - bounded single-producer single-consumer ring buffer.
//
// The control loop is the only producer and the publishing thread the only
// consumer. Both ends are wait-free: a full queue refuses the sample instead
// of blocking, and neither end allocates after construction. The producer
// writes into the slot in place (try_claim / commit) so a sample is copied
// exactly once.
#ifndef NASMC_TELEMETRY_SPSC_QUEUE_HPP
#define NASMC_TELEMETRY_SPSC_QUEUE_HPP

#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace nasmc {
namespace telemetry {

inline std::size_t round_up_to_power_of_two(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable<T>::value, "slots are reused without construction");

 public:
  explicit SpscQueue(std::size_t capacity)
      : capacity_(round_up_to_power_of_two(capacity < 1 ? 1 : capacity)),
        mask_(capacity_ - 1),
        slots_(new T[capacity_]()) {}

  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  std::size_t capacity() const { return capacity_; }

  // Producer: the free slot to fill, or nullptr when the queue is full.
  T* try_claim() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ >= capacity_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= capacity_) return nullptr;
    }
    return &slots_[head & mask_];
  }

  // Producer: makes the slot returned by try_claim() visible to the consumer.
  void commit() {
    head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  // Consumer: the oldest sample, or nullptr when the queue is empty.
  const T* front() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (cached_head_ == tail) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (cached_head_ == tail) return nullptr;
    }
    return &slots_[tail & mask_];
  }

  // Consumer: frees the slot returned by front().
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Either side, approximate while the other side runs.
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  // Producer and consumer indices a cache line apart so that the two
  // threads do not invalidate each other's line on every sample. Padding,
  // not alignas: C++14 operator new does not honour extended alignment.
  static constexpr std::size_t kCacheLine = 64;
  char pad_before_[kCacheLine];
  std::atomic<std::size_t> head_{0};
  std::size_t cached_tail_ = 0;  // producer's last view of tail_
  char pad_between_[kCacheLine];
  std::atomic<std::size_t> tail_{0};
  std::size_t cached_head_ = 0;  // consumer's last view of head_
  char pad_after_[kCacheLine];
};

}  // namespace telemetry
}  // namespace nasmc

#endif  // NASMC_TELEMETRY_SPSC_QUEUE_HPP
