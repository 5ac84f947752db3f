#include "seampath/orchestrator/sqlite.hpp"

#include <string>
#include <utility>

#include <sqlite3.h>

namespace seampath::orchestrator::sqlite {
namespace {

Error error_of(sqlite3* db, int rc) {
  const char* detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  return Error{db != nullptr ? sqlite3_extended_errcode(db) : rc,
               std::string("sqlite: ") + (detail != nullptr ? detail : sqlite3_errstr(rc))};
}

}  // namespace

bool Error::is_constraint() const noexcept { return (code & 0xff) == SQLITE_CONSTRAINT; }
bool Error::is_busy() const noexcept {
  return (code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED;
}

// --- Statement --------------------------------------------------------------------------

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Result<void> Statement::check(int rc) const {
  if (rc == SQLITE_OK) return {};
  return tl::make_unexpected(error_of(db_, rc));
}

Result<void> Statement::bind(int index, std::int64_t value) {
  return check(sqlite3_bind_int64(stmt_, index, value));
}
Result<void> Statement::bind(int index, double value) {
  return check(sqlite3_bind_double(stmt_, index, value));
}
Result<void> Statement::bind(int index, std::string_view text) {
  return check(sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT,
                                   SQLITE_UTF8));
}
Result<void> Statement::bind_blob(int index, std::span<const std::byte> bytes) {
  return check(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT));
}
Result<void> Statement::bind_null(int index) { return check(sqlite3_bind_null(stmt_, index)); }

Result<bool> Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return tl::make_unexpected(error_of(db_, rc));
}

Result<void> Statement::run() {
  for (;;) {
    auto row = step();
    if (!row) return tl::make_unexpected(row.error());
    if (!*row) return {};
  }
}

void Statement::reset() noexcept {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::column_int64(int index) const { return sqlite3_column_int64(stmt_, index); }
double Statement::column_double(int index) const { return sqlite3_column_double(stmt_, index); }
std::string Statement::column_text(int index) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, index));
  if (text == nullptr) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, index)));
}
bool Statement::column_is_null(int index) const {
  return sqlite3_column_type(stmt_, index) == SQLITE_NULL;
}

// --- Database ---------------------------------------------------------------------------

Result<Database> Database::open(const std::filesystem::path& file, DatabaseOptions options) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &raw,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE |
                                     SQLITE_OPEN_FULLMUTEX | SQLITE_OPEN_EXRESCODE,
                                 nullptr);
  Database db(raw);  // owns the handle even when opening failed
  if (rc != SQLITE_OK) return tl::make_unexpected(error_of(raw, rc));
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  // synchronous=FULL: an id returned to a client must survive a power cut, like its blob.
  std::string pragmas = "PRAGMA foreign_keys=ON; PRAGMA synchronous=FULL;";
  if (options.wal) pragmas += "PRAGMA journal_mode=WAL;";
  if (auto ok = db.exec(pragmas); !ok) return tl::make_unexpected(ok.error());
  return db;
}

Database::Database(Database&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
  }
  return *this;
}

// close_v2 defers the close until every Statement is finalized, so destruction order between
// a Database and its statements does not matter.
Database::~Database() { sqlite3_close_v2(db_); }

Result<void> Database::exec(std::string_view sql) {
  const std::string text(sql);  // sqlite3_exec needs a NUL-terminated string
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return {};
  Error error{sqlite3_extended_errcode(db_),
              std::string("sqlite: ") + (message != nullptr ? message : sqlite3_errstr(rc))};
  sqlite3_free(message);
  return tl::make_unexpected(std::move(error));
}

Result<Statement> Database::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                    SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
  if (rc != SQLITE_OK) return tl::make_unexpected(error_of(db_, rc));
  return Statement(db_, stmt);
}

std::int64_t Database::changes() const noexcept { return sqlite3_changes64(db_); }
std::int64_t Database::last_insert_rowid() const noexcept {
  return sqlite3_last_insert_rowid(db_);
}

// --- Transaction ------------------------------------------------------------------------

Result<Transaction> Transaction::begin(Database& db) {
  if (auto ok = db.exec("BEGIN IMMEDIATE"); !ok) return tl::make_unexpected(ok.error());
  return Transaction(db);
}

Transaction::Transaction(Transaction&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}

Transaction::~Transaction() {
  if (db_ != nullptr) (void)db_->exec("ROLLBACK");
}

Result<void> Transaction::commit() {
  if (db_ == nullptr) return tl::make_unexpected(Error{0, "sqlite: transaction already ended"});
  auto ok = db_->exec("COMMIT");
  if (ok) db_ = nullptr;  // a failed COMMIT leaves the transaction open for the rollback
  return ok;
}

}  // namespace seampath::orchestrator::sqlite
