#include "seampath/orchestrator/artifact_store.hpp"

#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/artifacts/sha256.hpp"
#include "temp_dir.hpp"

namespace seampath::orchestrator {
namespace {

using artifacts::ArtifactId;
using artifacts::ErrorCode;
using seampath::testing::count_files;
using seampath::testing::TempDir;

constexpr std::uint64_t limit = 1 << 20;

class ArtifactStoreTest : public ::testing::Test {
 protected:
  ArtifactStore open() {
    auto store = ArtifactStore::open(dir.path() / "data", limit);
    if (!store) throw std::runtime_error(store.error().message);
    return std::move(*store);
  }
  std::size_t blob_count() const { return count_files(dir.path() / "data/blobs/sha256"); }
  std::size_t temp_count() const { return count_files(dir.path() / "data/blobs/tmp"); }

  TempDir dir;
};

TEST_F(ArtifactStoreTest, PutThenInfoAndRead) {
  auto store = open();
  auto info = store.put("abc", "model/stl");
  ASSERT_TRUE(info) << info.error().message;
  EXPECT_EQ(info->id.str(), "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(info->size, 3u);
  EXPECT_EQ(info->media_type, "model/stl");
  ASSERT_EQ(info->created_at.size(), 24u);  // YYYY-MM-DDTHH:MM:SS.mmmZ
  EXPECT_EQ(info->created_at.back(), 'Z');

  auto found = store.info(info->id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->size, 3u);
  EXPECT_EQ(found->media_type, "model/stl");
  EXPECT_EQ(found->created_at, info->created_at);
  EXPECT_EQ(*store.read(info->id), "abc");
  EXPECT_EQ(*store.read_range(info->id, 1, 2), "bc");
  EXPECT_EQ(store.read_range(info->id, 2, 2).error().code, ErrorCode::out_of_range);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "data/seampath.db"));
}

TEST_F(ArtifactStoreTest, StreamedUploadMatchesOneShot) {
  auto store = open();
  std::string bytes(limit, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 31) ^ (i >> 9));
  auto upload = store.begin_upload("image/png");
  ASSERT_TRUE(upload);
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    ASSERT_TRUE(upload->write(std::string_view(bytes).substr(at, 7)));
  }
  auto info = upload->commit();
  ASSERT_TRUE(info) << info.error().message;
  EXPECT_EQ(info->id.hex(), artifacts::sha256_hex(bytes));
  EXPECT_EQ(info->size, limit);
  EXPECT_EQ(*store.read(info->id), bytes);
}

TEST_F(ArtifactStoreTest, SameBytesKeepFirstMediaType) {
  auto store = open();
  auto first = store.put("payload", "text/plain");
  auto second = store.put("payload", "application/json");
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->id, second->id);
  EXPECT_EQ(second->media_type, "text/plain");
  EXPECT_EQ(second->created_at, first->created_at);
  EXPECT_EQ(blob_count(), 1u);
}

TEST_F(ArtifactStoreTest, EmptyMediaTypeDefaults) {
  auto store = open();
  EXPECT_EQ(store.put("x", "")->media_type, "application/octet-stream");
}

TEST_F(ArtifactStoreTest, OverLimitFailsAndLeavesNothing) {
  auto store = open();
  auto upload = store.begin_upload("application/octet-stream");
  ASSERT_TRUE(upload);
  ASSERT_TRUE(upload->write(std::string(limit, 'a')));
  auto over = upload->write("a");
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().code, ErrorCode::too_large);
  EXPECT_EQ(upload->commit().error().code, ErrorCode::conflict);
  EXPECT_EQ(store.put(std::string(limit + 1, 'b'), "x").error().code, ErrorCode::too_large);
  EXPECT_EQ(blob_count() + temp_count(), 0u);
}

TEST_F(ArtifactStoreTest, DroppedUploadLeavesNothing) {
  auto store = open();
  {
    auto upload = store.begin_upload("text/plain");
    ASSERT_TRUE(upload && upload->write("never committed"));
  }
  EXPECT_EQ(blob_count() + temp_count(), 0u);
  const auto id = *ArtifactId::from_hex(artifacts::sha256_hex("never committed"));
  EXPECT_EQ(store.info(id).error().code, ErrorCode::not_found);
  EXPECT_EQ(store.read(id).error().code, ErrorCode::not_found);
}

TEST_F(ArtifactStoreTest, MetadataSurvivesReopen) {
  std::string created_at;
  ArtifactId id = *ArtifactId::from_hex(artifacts::sha256_hex("persist me"));
  {
    auto store = open();
    auto info = store.put("persist me", "model/obj");
    ASSERT_TRUE(info);
    created_at = info->created_at;
  }
  auto store = open();
  auto info = store.info(id);
  ASSERT_TRUE(info) << info.error().message;
  EXPECT_EQ(info->size, 10u);
  EXPECT_EQ(info->media_type, "model/obj");
  EXPECT_EQ(info->created_at, created_at);
  EXPECT_EQ(*store.read(id), "persist me");
}

TEST_F(ArtifactStoreTest, UploadOutlivesMovedStore) {
  auto store = open();
  auto upload = store.begin_upload("text/plain");
  ASSERT_TRUE(upload);
  ArtifactStore moved = std::move(store);
  ASSERT_TRUE(upload->write("late"));
  auto info = upload->commit();
  ASSERT_TRUE(info) << info.error().message;
  EXPECT_EQ(*moved.read(info->id), "late");
}

TEST_F(ArtifactStoreTest, ConcurrentPutsOfSameBytes) {
  auto store = open();
  const std::string bytes(100'000, 'z');
  std::vector<std::string> ids(8);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < ids.size(); ++t) {
    threads.emplace_back([&, t] {
      if (auto info = store.put(bytes, "text/plain")) ids[t] = info->id.str();
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()),
            std::set<std::string>{"sha256:" + artifacts::sha256_hex(bytes)});
  EXPECT_EQ(blob_count(), 1u);
  EXPECT_EQ(temp_count(), 0u);
}

}  // namespace
}  // namespace seampath::orchestrator
