#pragma once
// A thread-safe LRU cache bounded by total cost (e.g. bytes) and by entry count: compute
// services keep parsed inputs keyed by artifact id (DESIGN.md §1). Values are shared_ptr<const>
// so a caller keeps using a value that is evicted meanwhile.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include <tl/expected.hpp>

namespace seampath::artifacts {

struct LruCacheStats {
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t evictions = 0;
};

template <class Key, class Value, class Hash = std::hash<Key>>
class LruCache {
 public:
  using ValuePtr = std::shared_ptr<const Value>;

  LruCache(std::size_t max_cost, std::size_t max_entries)
      : max_cost_(max_cost), max_entries_(max_entries) {}

  // The cached value, now the most recently used; nullptr on a miss.
  ValuePtr get(const Key& key) {
    std::lock_guard lock(mutex_);
    return find_locked(key);
  }

  // Inserts or replaces, then evicts least-recently-used entries until both bounds hold.
  // A value costing more than max_cost alone (or a null one) is not cached: returns false.
  bool put(const Key& key, ValuePtr value, std::size_t cost) {
    std::lock_guard lock(mutex_);
    return insert_locked(key, std::move(value), cost);
  }

  bool erase(const Key& key) {
    std::lock_guard lock(mutex_);
    const auto it = index_.find(key);
    if (it == index_.end()) return false;
    remove_locked(it->second);
    return true;
  }

  void clear() {
    std::lock_guard lock(mutex_);
    entries_.clear();
    index_.clear();
    cost_ = 0;
  }

  // On a miss calls `loader()` -> tl::expected<std::pair<ValuePtr, std::size_t cost>, E> and
  // caches its value. The loader runs without the lock, so slow loads do not block other
  // keys; two threads missing the same key may both load, and the first value cached wins so
  // that both get the same instance. A failed load caches nothing.
  template <class Loader>
  auto get_or_load(const Key& key, Loader&& loader)
      -> tl::expected<ValuePtr, typename std::invoke_result_t<Loader&>::error_type> {
    if (auto hit = get(key)) return hit;
    auto loaded = std::invoke(loader);
    if (!loaded) return tl::make_unexpected(std::move(loaded).error());
    auto [value, cost] = std::move(*loaded);
    std::lock_guard lock(mutex_);
    if (const auto it = index_.find(key); it != index_.end()) {
      entries_.splice(entries_.begin(), entries_, it->second);
      return it->second->value;
    }
    insert_locked(key, value, cost);
    return value;
  }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return entries_.size();
  }
  std::size_t total_cost() const {
    std::lock_guard lock(mutex_);
    return cost_;
  }
  LruCacheStats stats() const {
    std::lock_guard lock(mutex_);
    return stats_;
  }
  std::size_t max_cost() const noexcept { return max_cost_; }
  std::size_t max_entries() const noexcept { return max_entries_; }

 private:
  struct Entry {
    Key key;
    ValuePtr value;
    std::size_t cost;
  };
  using List = std::list<Entry>;  // front = most recently used

  ValuePtr find_locked(const Key& key) {
    const auto it = index_.find(key);
    if (it == index_.end()) {
      ++stats_.misses;
      return nullptr;
    }
    ++stats_.hits;
    entries_.splice(entries_.begin(), entries_, it->second);
    return it->second->value;
  }

  bool insert_locked(const Key& key, ValuePtr value, std::size_t cost) {
    if (const auto it = index_.find(key); it != index_.end()) remove_locked(it->second);
    if (!value || cost > max_cost_ || max_entries_ == 0) return false;
    entries_.push_front(Entry{key, std::move(value), cost});
    index_.emplace(key, entries_.begin());
    cost_ += cost;
    while (cost_ > max_cost_ || entries_.size() > max_entries_) {
      remove_locked(std::prev(entries_.end()));
      ++stats_.evictions;
    }
    return true;
  }

  void remove_locked(typename List::iterator it) {
    cost_ -= it->cost;
    index_.erase(it->key);
    entries_.erase(it);
  }

  const std::size_t max_cost_;
  const std::size_t max_entries_;
  mutable std::mutex mutex_;
  List entries_;
  std::unordered_map<Key, typename List::iterator, Hash> index_;
  std::size_t cost_ = 0;
  LruCacheStats stats_;
};

}  // namespace seampath::artifacts
