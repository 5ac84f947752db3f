#include "seampath/artifacts/lru_cache.hpp"

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace seampath::artifacts {
namespace {

using Cache = LruCache<std::string, std::string>;
using Loaded = tl::expected<std::pair<std::shared_ptr<const std::string>, std::size_t>, int>;

std::shared_ptr<const std::string> value(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

TEST(LruCache, GetPutErase) {
  Cache cache(100, 10);
  EXPECT_EQ(cache.get("a"), nullptr);
  EXPECT_TRUE(cache.put("a", value("alpha"), 5));
  ASSERT_NE(cache.get("a"), nullptr);
  EXPECT_EQ(*cache.get("a"), "alpha");
  EXPECT_TRUE(cache.put("a", value("again"), 7));  // replaces, cost updated
  EXPECT_EQ(*cache.get("a"), "again");
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(cache.total_cost(), 7u);
  EXPECT_TRUE(cache.erase("a"));
  EXPECT_FALSE(cache.erase("a"));
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.total_cost(), 0u);
}

TEST(LruCache, EvictsLeastRecentlyUsedByCost) {
  Cache cache(10, 100);
  cache.put("a", value("a"), 4);
  cache.put("b", value("b"), 4);
  ASSERT_NE(cache.get("a"), nullptr);  // a is now more recent than b
  cache.put("c", value("c"), 4);       // 12 > 10: b goes
  EXPECT_NE(cache.get("a"), nullptr);
  EXPECT_EQ(cache.get("b"), nullptr);
  EXPECT_NE(cache.get("c"), nullptr);
  EXPECT_EQ(cache.total_cost(), 8u);
  cache.put("d", value("d"), 10);  // needs the whole budget: a and c go
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_NE(cache.get("d"), nullptr);
  EXPECT_EQ(cache.stats().evictions, 3u);
}

TEST(LruCache, EvictsLeastRecentlyUsedByCount) {
  Cache cache(1000, 2);
  cache.put("a", value("a"), 1);
  cache.put("b", value("b"), 1);
  ASSERT_NE(cache.get("a"), nullptr);
  cache.put("c", value("c"), 1);
  EXPECT_NE(cache.get("a"), nullptr);
  EXPECT_EQ(cache.get("b"), nullptr);
  EXPECT_NE(cache.get("c"), nullptr);
  EXPECT_EQ(cache.size(), 2u);
}

TEST(LruCache, OversizedValueIsNotCached) {
  Cache cache(10, 10);
  cache.put("a", value("a"), 3);
  EXPECT_FALSE(cache.put("big", value("big"), 11));
  EXPECT_EQ(cache.get("big"), nullptr);
  EXPECT_NE(cache.get("a"), nullptr);  // and it evicted nothing
}

TEST(LruCache, EvictedValueStaysValidForHolders) {
  Cache cache(1, 1);
  cache.put("a", value("alpha"), 1);
  auto held = cache.get("a");
  cache.put("b", value("beta"), 1);
  EXPECT_EQ(cache.get("a"), nullptr);
  EXPECT_EQ(*held, "alpha");
}

TEST(LruCache, GetOrLoadLoadsOnceAndCachesNoFailure) {
  Cache cache(100, 10);
  int loads = 0;
  auto loader = [&]() -> Loaded {
    ++loads;
    return std::pair{value("loaded"), std::size_t{6}};
  };
  auto first = cache.get_or_load("k", loader);
  auto second = cache.get_or_load("k", loader);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(**first, "loaded");
  EXPECT_EQ(first->get(), second->get());
  EXPECT_EQ(loads, 1);

  auto failed = cache.get_or_load("bad", [] { return Loaded(tl::make_unexpected(42)); });
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error(), 42);
  EXPECT_EQ(cache.get("bad"), nullptr);
}

TEST(LruCache, ConcurrentGetOrLoadSharesOneInstance) {
  Cache cache(1 << 20, 1000);
  std::atomic<int> loads = 0;
  std::vector<const std::string*> seen(8);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 1000; ++i) {
        auto v = cache.get_or_load("key" + std::to_string(i % 50), [&]() -> Loaded {
          ++loads;
          return std::pair{value("v"), std::size_t{1}};
        });
        if (i == 999 && v) seen[t] = v->get();
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(cache.size(), 50u);
  EXPECT_GE(loads.load(), 50);
  for (auto* p : seen) EXPECT_EQ(p, cache.get("key49").get());
}

}  // namespace
}  // namespace seampath::artifacts
