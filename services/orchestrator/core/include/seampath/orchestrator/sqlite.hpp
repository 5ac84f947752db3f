#pragma once
// Minimal RAII over the SQLite C API: a connection, prepared statements and a transaction
// guard, with failures as values. Shared by the artifact catalog and the job store.
//
// Thread safety: a Database may be used from several threads (it is opened in SQLite's
// serialized mode), but a Statement and a bind/step/read sequence belong to one thread at a
// time; owners serialize those with their own mutex.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

struct sqlite3;
struct sqlite3_stmt;

namespace seampath::orchestrator::sqlite {

struct Error {
  int code = 0;           // extended SQLite result code
  std::string message;

  bool is_constraint() const noexcept;  // SQLITE_CONSTRAINT family
  bool is_busy() const noexcept;        // SQLITE_BUSY or SQLITE_LOCKED
};

template <class T>
using Result = tl::expected<T, Error>;

class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite. Text and blobs are copied (SQLITE_TRANSIENT).
  Result<void> bind(int index, std::int64_t value);
  Result<void> bind(int index, double value);
  Result<void> bind(int index, std::string_view text);
  Result<void> bind_blob(int index, std::span<const std::byte> bytes);
  Result<void> bind_null(int index);
  Result<void> bind(int index, std::nullptr_t) { return bind_null(index); }
  // Any other integer (int, bool, uint64_t, ...) as a 64-bit integer.
  template <std::integral T>
  Result<void> bind(int index, T value) {
    return bind(index, static_cast<std::int64_t>(value));
  }
  // An empty optional as NULL.
  template <class T>
  Result<void> bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  // Binds parameters 1..N in order.
  template <class... Args>
  Result<void> bind_all(const Args&... args) {
    int index = 0;
    Result<void> ok;
    ((ok = ok ? bind(++index, args) : ok), ...);
    return ok;
  }

  // true: a row is ready to read; false: the statement has finished.
  Result<bool> step();
  // Steps to the end, discarding rows (for INSERT/UPDATE/DELETE).
  Result<void> run();
  // Makes the statement reusable: rewinds it and clears its bindings.
  void reset() noexcept;

  // Columns are 0-based. NULL reads as 0 / 0.0 / "".
  std::int64_t column_int64(int index) const;
  double column_double(int index) const;
  std::string column_text(int index) const;
  bool column_is_null(int index) const;

 private:
  friend class Database;
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  Result<void> check(int rc) const;

  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

struct DatabaseOptions {
  int busy_timeout_ms = 5000;  // wait this long for another connection's write lock
  bool wal = true;             // readers do not block the writer (and vice versa)
};

class Database {
 public:
  // Opens or creates the file; applies WAL, synchronous=FULL, foreign keys, busy timeout.
  static Result<Database> open(const std::filesystem::path& file, DatabaseOptions options = {});

  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more statements without parameters (schema, pragmas); rows are ignored.
  Result<void> exec(std::string_view sql);
  Result<Statement> prepare(std::string_view sql);
  std::int64_t changes() const noexcept;
  std::int64_t last_insert_rowid() const noexcept;
  sqlite3* handle() const noexcept { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  sqlite3* db_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back if destroyed before commit().
class Transaction {
 public:
  static Result<Transaction> begin(Database& db);
  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  Result<void> commit();

 private:
  explicit Transaction(Database& db) : db_(&db) {}
  Database* db_;
};

}  // namespace seampath::orchestrator::sqlite
