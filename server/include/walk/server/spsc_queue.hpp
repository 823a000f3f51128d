#pragma once
// A bounded single-producer single-consumer queue (a ring of capacity slots, lock free): the DDS
// thread hands requests to the control loop and the control loop hands replies, status and state
// back, without locks. Slots are constructed once; push moves into a slot, pop moves out, so a
// queue of plain values never allocates after construction.
#include <atomic>
#include <cstddef>
#include <new>
#include <optional>
#include <stdexcept>
#include <vector>

namespace walk::server {

template <typename T>
class SpscQueue {
 public:
  // capacity: the number of elements it holds at most (>= 1).
  explicit SpscQueue(std::size_t capacity) : slots_(capacity + 1) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity must be at least 1");
  }
  // Every slot a copy of `prototype` (e.g. a state sample sized for the robot), so that filling a
  // slot in place (beginPush) and reading it in place (front) never reallocates.
  SpscQueue(std::size_t capacity, const T& prototype) : slots_(capacity + 1, prototype) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity must be at least 1");
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  std::size_t capacity() const { return slots_.size() - 1; }

  // Producer. False (value untouched) when full.
  bool push(T&& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = advance(head);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    slots_[head] = std::move(value);
    head_.store(next, std::memory_order_release);
    return true;
  }
  // Producer: a slot to fill in place (no move), committed by commitPush(); nullptr when full.
  T* beginPush() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (advance(head) == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head];
  }
  void commitPush() { head_.store(advance(head_.load(std::memory_order_relaxed)), std::memory_order_release); }

  // Consumer. False when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = std::move(slots_[tail]);
    tail_.store(advance(tail), std::memory_order_release);
    return true;
  }
  // Consumer: the oldest element in place, released by commitPop(); nullptr when empty.
  T* front() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[tail];
  }
  void commitPop() { tail_.store(advance(tail_.load(std::memory_order_relaxed)), std::memory_order_release); }

  bool empty() const { return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire); }
  // Elements queued (exact for the calling side's own view; either side may call it).
  std::size_t size() const {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return h >= t ? h - t : h + slots_.size() - t;
  }

 private:
  std::size_t advance(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }

  std::vector<T> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot to write (producer)
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot to read (consumer)
};

}  // namespace walk::server
