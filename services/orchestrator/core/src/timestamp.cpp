#include "seampath/orchestrator/timestamp.hpp"

#include <cstdio>
#include <ctime>

namespace seampath::orchestrator {

std::string format_utc_iso8601(std::chrono::system_clock::time_point time) {
  using namespace std::chrono;
  // floor, not truncation toward zero, so times before 1970 format correctly too.
  const auto ms = floor<milliseconds>(time);
  const auto secs = floor<seconds>(ms);
  const std::time_t t = system_clock::to_time_t(secs);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[96];  // room for any int the compiler cannot rule out
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>((ms - secs).count()));
  return text;
}

}  // namespace seampath::orchestrator
