#include "seampath/orchestrator/sqlite.hpp"

#include <gtest/gtest.h>

#include "seampath/orchestrator/timestamp.hpp"
#include "temp_dir.hpp"

namespace seampath::orchestrator {
namespace {

using seampath::testing::TempDir;

TEST(Sqlite, OpensInWalModeAndRoundTripsValues) {
  TempDir dir;
  auto db = sqlite::Database::open(dir.path() / "t.db");
  ASSERT_TRUE(db) << db.error().message;
  auto mode = db->prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode && *mode->step());
  EXPECT_EQ(mode->column_text(0), "wal");

  ASSERT_TRUE(db->exec("CREATE TABLE t (i INTEGER, d REAL, s TEXT, n TEXT)"));
  auto insert = db->prepare("INSERT INTO t VALUES (?, ?, ?, ?)");
  ASSERT_TRUE(insert);
  ASSERT_TRUE(insert->bind_all(std::int64_t{1} << 40, 2.5, std::string_view("x\0y", 3), nullptr));
  ASSERT_TRUE(insert->run());
  EXPECT_EQ(db->changes(), 1);

  auto select = db->prepare("SELECT i, d, s, n FROM t");
  ASSERT_TRUE(select);
  ASSERT_TRUE(*select->step());
  EXPECT_EQ(select->column_int64(0), std::int64_t{1} << 40);
  EXPECT_EQ(select->column_double(1), 2.5);
  EXPECT_EQ(select->column_text(2), std::string("x\0y", 3));
  EXPECT_TRUE(select->column_is_null(3));
  EXPECT_FALSE(*select->step());
}

TEST(Sqlite, BindsAnEmptyOptionalAsNull) {
  TempDir dir;
  auto db = sqlite::Database::open(dir.path() / "t.db");
  ASSERT_TRUE(db && db->exec("CREATE TABLE o (a TEXT, b TEXT, c INTEGER)"));
  auto insert = db->prepare("INSERT INTO o VALUES (?, ?, ?)");
  ASSERT_TRUE(insert);
  ASSERT_TRUE(insert->bind_all(std::optional<std::string>("key"), std::optional<std::string_view>(),
                               std::optional<int>(7)));
  ASSERT_TRUE(insert->run());

  auto select = db->prepare("SELECT a, b, c FROM o");
  ASSERT_TRUE(select && *select->step());
  EXPECT_EQ(select->column_text(0), "key");
  EXPECT_TRUE(select->column_is_null(1));
  EXPECT_EQ(select->column_int64(2), 7);
}

TEST(Sqlite, ErrorsAreValues) {
  TempDir dir;
  auto db = sqlite::Database::open(dir.path() / "t.db");
  ASSERT_TRUE(db);
  EXPECT_FALSE(db->prepare("SELECT FROM nowhere"));
  ASSERT_TRUE(db->exec("CREATE TABLE u (k TEXT PRIMARY KEY)"));
  ASSERT_TRUE(db->exec("INSERT INTO u VALUES ('a')"));
  auto dup = db->exec("INSERT INTO u VALUES ('a')");
  ASSERT_FALSE(dup);
  EXPECT_TRUE(dup.error().is_constraint());
  EXPECT_FALSE(sqlite::Database::open(dir.path() / "missing-dir" / "t.db"));
}

TEST(Sqlite, TransactionRollsBackUnlessCommitted) {
  TempDir dir;
  auto db = sqlite::Database::open(dir.path() / "t.db");
  ASSERT_TRUE(db && db->exec("CREATE TABLE v (x INTEGER)"));
  {
    auto tx = sqlite::Transaction::begin(*db);
    ASSERT_TRUE(tx && db->exec("INSERT INTO v VALUES (1)"));
  }
  {
    auto tx = sqlite::Transaction::begin(*db);
    ASSERT_TRUE(tx && db->exec("INSERT INTO v VALUES (2)"));
    ASSERT_TRUE(tx->commit());
  }
  auto sum = db->prepare("SELECT count(*), sum(x) FROM v");
  ASSERT_TRUE(sum && *sum->step());
  EXPECT_EQ(sum->column_int64(0), 1);
  EXPECT_EQ(sum->column_int64(1), 2);
}

TEST(Timestamp, FormatsUtcWithMilliseconds) {
  using namespace std::chrono;
  const sys_time<milliseconds> t = sys_days{year{2024} / 5 / 1} + hours{12} + minutes{34} +
                                   seconds{56} + milliseconds{789};
  EXPECT_EQ(format_utc_iso8601(t), "2024-05-01T12:34:56.789Z");
  EXPECT_EQ(format_utc_iso8601(system_clock::time_point{}), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(format_utc_iso8601(sys_days{year{1969} / 12 / 31} + hours{23} + minutes{59} +
                               seconds{59} + milliseconds{500}),
            "1969-12-31T23:59:59.500Z");
}

}  // namespace
}  // namespace seampath::orchestrator
