#include "seampath/artifacts/blob_store.hpp"

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/artifacts/sha256.hpp"
#include "temp_dir.hpp"

namespace seampath::artifacts {
namespace {

namespace fs = std::filesystem;
using seampath::testing::count_files;
using seampath::testing::TempDir;

std::string pattern(std::size_t n) {
  std::string bytes(n, '\0');
  std::uint32_t x = 12345;
  for (auto& c : bytes) {
    x = x * 1664525u + 1013904223u;  // any fixed byte sequence will do
    c = static_cast<char>(x >> 24);
  }
  return bytes;
}

class BlobStoreTest : public ::testing::Test {
 protected:
  BlobStore open() {
    auto store = BlobStore::open(dir.path());
    if (!store) throw std::runtime_error(store.error().message);
    return std::move(*store);
  }
  std::size_t blob_count() const { return count_files(dir.path() / "sha256"); }
  std::size_t temp_count() const { return count_files(dir.path() / "tmp"); }

  TempDir dir;
};

TEST_F(BlobStoreTest, PutStoresUnderTheContentAddress) {
  auto store = open();
  auto ref = store.put("abc");
  ASSERT_TRUE(ref) << ref.error().message;
  EXPECT_EQ(ref->id.str(), "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(ref->size, 3u);
  EXPECT_EQ(store.path(ref->id),
            dir.path() / "sha256" / "ba" / "7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(store.exists(ref->id));
  EXPECT_EQ(*store.size(ref->id), 3u);
  EXPECT_EQ(*store.read(ref->id), "abc");
}

TEST_F(BlobStoreTest, ChunkedUploadHashesLikeOneShot) {
  auto store = open();
  const std::string bytes = pattern(1 << 20);
  auto writer = store.begin_write();
  ASSERT_TRUE(writer);
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    ASSERT_TRUE(writer->write(std::string_view(bytes).substr(at, 7)));
  }
  auto ref = writer->commit();
  ASSERT_TRUE(ref) << ref.error().message;
  EXPECT_EQ(ref->id.hex(), sha256_hex(bytes));
  EXPECT_EQ(ref->size, bytes.size());
  EXPECT_EQ(*store.read(ref->id), bytes);
  EXPECT_EQ(temp_count(), 0u);
}

TEST_F(BlobStoreTest, SameBytesSameIdOneFile) {
  auto store = open();
  auto first = store.put("same bytes");
  auto writer = store.begin_write();
  ASSERT_TRUE(writer && writer->write("same ") && writer->write("bytes"));
  auto second = writer->commit();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->id, second->id);
  EXPECT_EQ(blob_count(), 1u);
  EXPECT_EQ(temp_count(), 0u);
}

TEST_F(BlobStoreTest, WriterOverLimitFailsAndLeavesNothing) {
  auto store = open();
  auto writer = store.begin_write(10);
  ASSERT_TRUE(writer);
  ASSERT_TRUE(writer->write("0123456789"));  // exactly the limit is fine
  auto over = writer->write("x");
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().code, ErrorCode::too_large);
  EXPECT_EQ(blob_count(), 0u);
  EXPECT_EQ(temp_count(), 0u);
  auto commit = writer->commit();
  ASSERT_FALSE(commit);
  EXPECT_EQ(commit.error().code, ErrorCode::conflict);
  EXPECT_EQ(blob_count(), 0u);

  auto put = store.put("01234567890", 10);
  ASSERT_FALSE(put);
  EXPECT_EQ(put.error().code, ErrorCode::too_large);
  EXPECT_EQ(blob_count() + temp_count(), 0u);
}

TEST_F(BlobStoreTest, WriterDestroyedWithoutCommitLeavesNothing) {
  auto store = open();
  {
    auto writer = store.begin_write();
    ASSERT_TRUE(writer && writer->write(pattern(200'000)));
    EXPECT_EQ(temp_count(), 1u);
  }
  EXPECT_EQ(blob_count() + temp_count(), 0u);

  auto writer = store.begin_write();
  ASSERT_TRUE(writer && writer->write("abandoned"));
  BlobWriter moved = std::move(*writer);  // ownership moves, the file stays until then
  EXPECT_EQ(temp_count(), 1u);
  moved.abort();
  EXPECT_EQ(blob_count() + temp_count(), 0u);
}

TEST_F(BlobStoreTest, ReadRange) {
  auto store = open();
  const auto id = store.put("0123456789")->id;
  EXPECT_EQ(*store.read_range(id, 0, 10), "0123456789");
  EXPECT_EQ(*store.read_range(id, 3, 4), "3456");
  EXPECT_EQ(*store.read_range(id, 10, 0), "");
  for (auto [offset, length] : {std::pair<std::uint64_t, std::uint64_t>{8, 3},
                                {11, 0},
                                {1, UINT64_MAX},
                                {UINT64_MAX, 2}}) {
    auto slice = store.read_range(id, offset, length);
    ASSERT_FALSE(slice) << offset << "+" << length;
    EXPECT_EQ(slice.error().code, ErrorCode::out_of_range);
  }
}

TEST_F(BlobStoreTest, MissingBlobIsNotFound) {
  auto store = open();
  const auto id = *ArtifactId::from_hex(sha256_hex("never stored"));
  EXPECT_FALSE(store.exists(id));
  EXPECT_EQ(store.size(id).error().code, ErrorCode::not_found);
  EXPECT_EQ(store.read(id).error().code, ErrorCode::not_found);
  EXPECT_EQ(store.read_range(id, 0, 0).error().code, ErrorCode::not_found);
}

TEST_F(BlobStoreTest, OpenRemovesStaleTempFilesOnly) {
  open();
  const auto stale = dir.path() / "tmp" / "upload-stale1";
  const auto fresh = dir.path() / "tmp" / "upload-fresh1";
  std::ofstream(stale) << "left by a crash";
  std::ofstream(fresh) << "another process is writing this";
  fs::last_write_time(stale, fs::file_time_type::clock::now() - std::chrono::hours(2));
  open();
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(fresh));
  ASSERT_TRUE(BlobStore::open(dir.path(), BlobStoreOptions{std::chrono::seconds(0)}));
  EXPECT_FALSE(fs::exists(fresh));
}

TEST_F(BlobStoreTest, ConcurrentPutsOfSameBytesGiveOneBlob) {
  auto store = open();
  const std::string bytes = pattern(300'000);
  std::vector<std::string> ids(8);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < ids.size(); ++t) {
    threads.emplace_back([&, t] {
      // Streamed, so that no thread can skip the write by finding the blob already there.
      auto writer = store.begin_write();
      if (!writer) return;
      for (std::size_t at = 0; at < bytes.size(); at += 4096) {
        if (!writer->write(std::string_view(bytes).substr(at, 4096))) return;
      }
      if (auto ref = writer->commit()) ids[t] = ref->id.str();
    });
  }
  for (auto& thread : threads) thread.join();
  for (const auto& id : ids) EXPECT_EQ(id, "sha256:" + sha256_hex(bytes));
  EXPECT_EQ(blob_count(), 1u);
  EXPECT_EQ(temp_count(), 0u);
}

}  // namespace
}  // namespace seampath::artifacts
