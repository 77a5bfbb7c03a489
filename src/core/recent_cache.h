#pragma once
// A thread-safe, byte-bounded least-recently-used memo of immutable values keyed by string: for
// values that are pure functions of their key but too large or too short-lived for the disk cache
// (a descriptor set read once for many fits, the spectrum of a perturbed mesh that two spectral
// families need).
#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace pr {

template <class Value>
class RecentCache {
 public:
  // `bytes_of` measures a value; the memo keeps the most recent values while their total stays
  // within `capacity_bytes` (the newest one is always kept, however large).
  RecentCache(std::size_t capacity_bytes, std::function<std::size_t(const Value&)> bytes_of)
      : capacity_bytes_(capacity_bytes), bytes_of_(std::move(bytes_of)) {}

  // The value for `key`, computed by `make` on a miss. `make` runs without the lock held, so two
  // threads missing the same key may both compute it; the values are equal (pure function of the key).
  std::shared_ptr<const Value> get(const std::string& key, const std::function<Value()>& make) {
    {
      std::lock_guard lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it)
        if (it->key == key) {
          entries_.splice(entries_.end(), entries_, it);  // now most recent
          ++hits_;
          return it->value;
        }
    }
    auto made = std::make_shared<const Value>(make());
    const std::size_t bytes = bytes_of_(*made);
    std::lock_guard lock(mutex_);
    ++misses_;
    entries_.push_back(Entry{key, made, bytes});
    total_bytes_ += bytes;
    while (entries_.size() > 1 && total_bytes_ > capacity_bytes_) {  // least recently used first
      total_bytes_ -= entries_.front().bytes;
      entries_.pop_front();
    }
    return made;
  }

  struct Stats {
    std::size_t hits = 0, misses = 0, entries = 0, bytes = 0;
  };
  // One consistent snapshot (a single lock) of the counters and the memo's current contents.
  Stats stats() const {
    std::lock_guard lock(mutex_);
    return Stats{hits_, misses_, entries_.size(), total_bytes_};
  }

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const Value> value;
    std::size_t bytes;
  };
  const std::size_t capacity_bytes_;
  const std::function<std::size_t(const Value&)> bytes_of_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // least recent first
  std::size_t total_bytes_ = 0;
  std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

}  // namespace pr
