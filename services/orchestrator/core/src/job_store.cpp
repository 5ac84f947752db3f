#include "seampath/orchestrator/job_store.hpp"

#include <type_traits>
#include <utility>

#include "seampath/orchestrator/sqlite.hpp"
#include "seampath/orchestrator/timestamp.hpp"

namespace seampath::orchestrator {
namespace {

constexpr std::string_view kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs (
  seq              INTEGER PRIMARY KEY AUTOINCREMENT,  -- submission order, the paging cursor
  id               TEXT NOT NULL UNIQUE,
  idempotency_key  TEXT UNIQUE,
  state            TEXT NOT NULL,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  request          TEXT NOT NULL,  -- JSON, as accepted
  result           TEXT,           -- JSON
  error            TEXT,           -- JSON
  created_at TEXT NOT NULL, updated_at TEXT NOT NULL, started_at TEXT, finished_at TEXT
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs (state, seq);
CREATE TABLE IF NOT EXISTS job_steps (
  job_id      TEXT NOT NULL REFERENCES jobs (id),
  position    INTEGER NOT NULL,
  name        TEXT NOT NULL,
  state       TEXT NOT NULL,
  attempt     INTEGER NOT NULL DEFAULT 0,
  started_at  TEXT, finished_at TEXT,
  error       TEXT,  -- JSON
  output      TEXT,  -- JSON: the service's response, what a resumed job continues from
  PRIMARY KEY (job_id, name)
);
CREATE TABLE IF NOT EXISTS job_events (
  seq    INTEGER PRIMARY KEY AUTOINCREMENT,
  job_id TEXT NOT NULL,
  type   TEXT NOT NULL,
  data   TEXT NOT NULL,
  at     TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS job_events_job ON job_events (job_id, seq);
)sql";

constexpr std::string_view kJobColumns =
    "id, idempotency_key, state, cancel_requested, request, result, error, created_at, updated_at, "
    "started_at, finished_at, seq";

std::string err(const sqlite::Error& e) { return "job database: " + e.message; }

nlohmann::json json_column(const sqlite::Statement& s, int i) {
  if (s.column_is_null(i)) return nullptr;
  return nlohmann::json::parse(s.column_text(i), nullptr, false);
}

std::string dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

JobRecord read_job(const sqlite::Statement& s) {
  JobRecord r;
  r.id = s.column_text(0);
  if (!s.column_is_null(1)) r.idempotency_key = s.column_text(1);
  r.state = job_state_from(s.column_text(2)).value_or(JobState::failed);
  r.cancel_requested = s.column_int64(3) != 0;
  r.request = json_column(s, 4);
  r.result = json_column(s, 5);
  r.error = json_column(s, 6);
  r.created_at = s.column_text(7);
  r.updated_at = s.column_text(8);
  r.started_at = s.column_text(9);
  r.finished_at = s.column_text(10);
  return r;
}

// Prepares `sql` and binds `args` to ?1..?N (an empty optional as NULL).
template <class... Args>
StoreResult<sqlite::Statement> prepare(sqlite::Database& db, std::string_view sql, const Args&... args) {
  auto st = db.prepare(sql);
  if (!st) return tl::make_unexpected(err(st.error()));
  if (auto ok = st->bind_all(args...); !ok) return tl::make_unexpected(err(ok.error()));
  return std::move(*st);
}

// Runs `sql` with `args` bound; for statements without rows.
template <class... Args>
StoreResult<void> run(sqlite::Database& db, std::string_view sql, const Args&... args) {
  auto st = prepare(db, sql, args...);
  if (!st) return tl::make_unexpected(st.error());
  if (auto ok = st->run(); !ok) return tl::make_unexpected(err(ok.error()));
  return {};
}

// Runs the query `sql` with `args` bound; `read` turns the statement at each row into one element.
template <class Read, class... Args>
auto query(sqlite::Database& db, std::string_view sql, Read read, const Args&... args)
    -> StoreResult<std::vector<std::invoke_result_t<Read&, const sqlite::Statement&>>> {
  std::vector<std::invoke_result_t<Read&, const sqlite::Statement&>> rows;
  auto st = prepare(db, sql, args...);
  if (!st) return tl::make_unexpected(st.error());
  for (;;) {
    auto row = st->step();
    if (!row) return tl::make_unexpected(err(row.error()));
    if (!*row) return rows;
    rows.push_back(read(*st));
  }
}

// A job and its seq, the paging cursor (kJobColumns' last).
std::pair<JobRecord, std::int64_t> read_job_and_seq(const sqlite::Statement& s) {
  return {read_job(s), s.column_int64(11)};
}

StepRecord read_step(const sqlite::Statement& s) {
  StepRecord r;
  r.name = s.column_text(0);
  r.state = step_state_from(s.column_text(1)).value_or(StepState::failed);
  r.attempt = static_cast<int>(s.column_int64(2));
  r.started_at = s.column_text(3);
  r.finished_at = s.column_text(4);
  r.error = json_column(s, 5);
  r.output = json_column(s, 6);
  return r;
}

JobEvent read_event(const sqlite::Statement& s) {
  return {s.column_int64(0), s.column_text(1), json_column(s, 2), s.column_text(3)};
}

StoreResult<void> append_event(sqlite::Database& db, const std::string& id, std::string_view type,
                               const nlohmann::json& data, const std::string& at) {
  return run(db, "INSERT INTO job_events (job_id, type, data, at) VALUES (?1, ?2, ?3, ?4)",
             std::string_view(id), type, std::string_view(dump(data)), std::string_view(at));
}

std::string_view opt_text(const std::string& s) { return s; }

}  // namespace

struct JobStore::Impl {
  explicit Impl(sqlite::Database d) : db(std::move(d)) {}
  std::mutex mutex;
  sqlite::Database db;

  // `where` is a unique column (id, idempotency_key): one row at most.
  StoreResult<std::optional<JobRecord>> get_locked(std::string_view where, std::string_view key) {
    auto jobs = query(db, "SELECT " + std::string(kJobColumns) + " FROM jobs WHERE " + std::string(where) + " = ?1",
                      read_job, key);
    if (!jobs) return tl::make_unexpected(jobs.error());
    if (jobs->empty()) return std::optional<JobRecord>{};
    return std::optional<JobRecord>{std::move(jobs->front())};
  }

  // Wraps a change in a transaction; `body` returns the event to append.
  template <class Body>
  StoreResult<void> change(Body&& body) {
    auto tx = sqlite::Transaction::begin(db);
    if (!tx) return tl::make_unexpected(err(tx.error()));
    if (auto ok = body(); !ok) return ok;
    if (auto ok = tx->commit(); !ok) return tl::make_unexpected(err(ok.error()));
    return {};
  }
};

JobStore::JobStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
JobStore::~JobStore() = default;

StoreResult<std::unique_ptr<JobStore>> JobStore::open(const std::filesystem::path& db_file) {
  auto db = sqlite::Database::open(db_file);
  if (!db) return tl::make_unexpected(err(db.error()));
  if (auto ok = db->exec(kSchema); !ok) return tl::make_unexpected(err(ok.error()));
  auto impl = std::make_unique<Impl>(std::move(*db));
  return std::unique_ptr<JobStore>(new JobStore(std::move(impl)));
}

StoreResult<CreatedJob> JobStore::create(const NewJob& job) {
  std::unique_lock lock(impl_->mutex);
  if (job.idempotency_key) {
    auto existing = impl_->get_locked("idempotency_key", *job.idempotency_key);
    if (!existing) return tl::make_unexpected(existing.error());
    if (*existing) return CreatedJob{std::move(**existing), false};
  }
  const std::string now = utc_now_iso8601();
  auto ok = impl_->change([&]() -> StoreResult<void> {
    if (auto r = run(impl_->db,
                     "INSERT INTO jobs (id, idempotency_key, state, request, created_at, updated_at) "
                     "VALUES (?1, ?2, 'queued', ?3, ?4, ?4)",
                     std::string_view(job.id), job.idempotency_key, std::string_view(dump(job.request)),
                     std::string_view(now));
        !r) {
      return r;
    }
    for (std::size_t i = 0; i < job.steps.size(); ++i) {
      if (auto r = run(impl_->db, "INSERT INTO job_steps (job_id, position, name, state) VALUES (?1, ?2, ?3, 'pending')",
                       std::string_view(job.id), i, std::string_view(job.steps[i]));
          !r) {
        return r;
      }
    }
    return append_event(impl_->db, job.id, "job", {{"id", job.id}, {"state", "queued"}}, now);
  });
  if (!ok) return tl::make_unexpected(ok.error());
  auto created = impl_->get_locked("id", job.id);
  lock.unlock();
  notify();
  if (!created) return tl::make_unexpected(created.error());
  if (!*created) return tl::make_unexpected(std::string("job vanished after insert"));
  return CreatedJob{std::move(**created), true};
}

StoreResult<std::optional<JobRecord>> JobStore::get(const std::string& id) {
  std::lock_guard lock(impl_->mutex);
  return impl_->get_locked("id", id);
}

StoreResult<std::optional<JobRecord>> JobStore::find_by_key(const std::string& key) {
  std::lock_guard lock(impl_->mutex);
  return impl_->get_locked("idempotency_key", key);
}

StoreResult<std::vector<StepRecord>> JobStore::steps(const std::string& id) {
  std::lock_guard lock(impl_->mutex);
  return query(impl_->db,
               "SELECT name, state, attempt, started_at, finished_at, error, output FROM job_steps "
               "WHERE job_id = ?1 ORDER BY position",
               read_step, std::string_view(id));
}

StoreResult<JobPage> JobStore::list(const JobFilter& f) {
  std::lock_guard lock(impl_->mutex);
  const std::optional<std::string_view> state = f.state ? std::optional(to_string(*f.state)) : std::nullopt;
  // One more than the limit tells whether another page follows.
  auto rows = query(impl_->db,
                    "SELECT " + std::string(kJobColumns) +
                        " FROM jobs WHERE (?1 IS NULL OR state = ?1) AND created_at >= ?2 "
                        "AND (?3 = 0 OR seq < ?3) ORDER BY seq DESC LIMIT ?4",
                    read_job_and_seq, state, std::string_view(f.since), f.before, f.limit + 1);
  if (!rows) return tl::make_unexpected(rows.error());
  JobPage page;
  for (auto& [job, seq] : *rows) page.jobs.push_back(std::move(job));
  if (static_cast<int>(page.jobs.size()) > f.limit) {
    page.jobs.pop_back();
    page.next_cursor = (*rows)[static_cast<std::size_t>(f.limit) - 1].second;
  }
  return page;
}

StoreResult<std::vector<std::string>> JobStore::unfinished() {
  std::lock_guard lock(impl_->mutex);
  return query(impl_->db, "SELECT id FROM jobs WHERE state IN ('queued', 'running') ORDER BY seq",
               [](const sqlite::Statement& s) { return s.column_text(0); });
}

StoreResult<void> JobStore::set_state(const std::string& id, JobState state, const nlohmann::json& result,
                                      const nlohmann::json& error) {
  const std::string now = utc_now_iso8601();
  {
    std::lock_guard lock(impl_->mutex);
    auto ok = impl_->change([&]() -> StoreResult<void> {
      const std::string res = result.is_null() ? "" : dump(result);
      const std::string e = error.is_null() ? "" : dump(error);
      auto r = run(impl_->db,
                   "UPDATE jobs SET state = ?2, updated_at = ?3, result = NULLIF(?4, ''), error = NULLIF(?5, ''), "
                   "started_at = CASE WHEN ?2 = 'running' AND started_at IS NULL THEN ?3 ELSE started_at END, "
                   "finished_at = CASE WHEN ?6 THEN ?3 ELSE finished_at END WHERE id = ?1",
                   std::string_view(id), to_string(state), std::string_view(now), std::string_view(res),
                   std::string_view(e), is_terminal(state));
      if (!r) return r;
      nlohmann::json data = {{"id", id}, {"state", to_string(state)}};
      if (!error.is_null()) data["error"] = error;
      if (result.is_object() && result.contains("verdict")) data["verdict"] = result["verdict"];
      return append_event(impl_->db, id, "job", data, now);
    });
    if (!ok) return ok;
  }
  notify();
  return {};
}

StoreResult<void> JobStore::save_step(const std::string& id, const StepRecord& s) {
  const std::string now = utc_now_iso8601();
  {
    std::lock_guard lock(impl_->mutex);
    auto ok = impl_->change([&]() -> StoreResult<void> {
      const std::string e = s.error.is_null() ? "" : dump(s.error);
      const std::string out = s.output.is_null() ? "" : dump(s.output);
      auto r = run(impl_->db,
                   "UPDATE job_steps SET state = ?3, attempt = ?4, started_at = NULLIF(?5, ''), "
                   "finished_at = NULLIF(?6, ''), error = NULLIF(?7, ''), output = NULLIF(?8, '') "
                   "WHERE job_id = ?1 AND name = ?2",
                   std::string_view(id), std::string_view(s.name), to_string(s.state), s.attempt,
                   opt_text(s.started_at), opt_text(s.finished_at), std::string_view(e), std::string_view(out));
      if (!r) return r;
      if (r = run(impl_->db, "UPDATE jobs SET updated_at = ?2 WHERE id = ?1", std::string_view(id),
                  std::string_view(now));
          !r) {
        return r;
      }
      nlohmann::json data = {{"id", id}, {"step", s.name}, {"state", to_string(s.state)}, {"attempt", s.attempt}};
      if (!s.error.is_null()) data["error"] = s.error;
      return append_event(impl_->db, id, "step", data, now);
    });
    if (!ok) return ok;
  }
  notify();
  return {};
}

StoreResult<std::optional<JobState>> JobStore::request_cancel(const std::string& id) {
  std::optional<JobState> state;
  {
    std::lock_guard lock(impl_->mutex);
    auto job = impl_->get_locked("id", id);
    if (!job) return tl::make_unexpected(job.error());
    if (!*job) return std::optional<JobState>{};
    state = (*job)->state;
    if (!is_terminal(*state)) {
      if (auto r = run(impl_->db, "UPDATE jobs SET cancel_requested = 1 WHERE id = ?1", std::string_view(id)); !r) {
        return tl::make_unexpected(r.error());
      }
    }
  }
  return state;
}

StoreResult<std::vector<JobEvent>> JobStore::events_after(const std::string& id, std::int64_t seq) {
  std::lock_guard lock(impl_->mutex);
  return query(impl_->db, "SELECT seq, type, data, at FROM job_events WHERE job_id = ?1 AND seq > ?2 ORDER BY seq",
               read_event, std::string_view(id), seq);
}

std::uint64_t JobStore::version() const {
  std::lock_guard lock(change_mutex_);
  return version_;
}

void JobStore::wait_for_change(std::uint64_t version, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(change_mutex_);
  changed_.wait_until(lock, deadline, [&] { return version_ != version; });
}

void JobStore::notify() {
  {
    std::lock_guard lock(change_mutex_);
    ++version_;
  }
  changed_.notify_all();
}

}  // namespace seampath::orchestrator
