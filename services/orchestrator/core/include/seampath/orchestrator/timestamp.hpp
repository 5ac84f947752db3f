#pragma once
// Timestamps as stored in the database and shown by the API: ISO-8601 in UTC with
// millisecond precision, e.g. "2024-05-01T12:34:56.789Z". Fixed width, so they sort as text.

#include <chrono>
#include <string>

namespace seampath::orchestrator {

std::string format_utc_iso8601(std::chrono::system_clock::time_point time);
inline std::string utc_now_iso8601() { return format_utc_iso8601(std::chrono::system_clock::now()); }

}  // namespace seampath::orchestrator
