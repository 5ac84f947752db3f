#include "seampath/orchestrator/job_model.hpp"

#include <array>
#include <utility>

namespace seampath::orchestrator {
namespace {

constexpr std::array<std::pair<JobState, std::string_view>, 6> kJobStates = {{
    {JobState::queued, "queued"},       {JobState::running, "running"},
    {JobState::succeeded, "succeeded"}, {JobState::flagged, "flagged"},
    {JobState::failed, "failed"},       {JobState::cancelled, "cancelled"}}};
constexpr std::array<std::pair<StepState, std::string_view>, 6> kStepStates = {{
    {StepState::pending, "pending"},     {StepState::running, "running"},
    {StepState::succeeded, "succeeded"}, {StepState::failed, "failed"},
    {StepState::skipped, "skipped"},     {StepState::cancelled, "cancelled"}}};

template <class E, std::size_t N>
std::string_view name_of(const std::array<std::pair<E, std::string_view>, N>& table, E value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "unknown";
}

template <class E, std::size_t N>
std::optional<E> value_of(const std::array<std::pair<E, std::string_view>, N>& table, std::string_view s) {
  for (const auto& [v, name] : table) {
    if (name == s) return v;
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(JobState s) { return name_of(kJobStates, s); }
std::string_view to_string(StepState s) { return name_of(kStepStates, s); }
std::optional<JobState> job_state_from(std::string_view s) { return value_of(kJobStates, s); }
std::optional<StepState> step_state_from(std::string_view s) { return value_of(kStepStates, s); }

bool is_terminal(JobState s) {
  return s == JobState::succeeded || s == JobState::flagged || s == JobState::failed ||
         s == JobState::cancelled;
}

}  // namespace seampath::orchestrator
