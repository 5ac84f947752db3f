# A job's steps with each one's wall time from its timestamps (ISO 8601 with milliseconds):
# "load_mesh succeeded 33 ms, path succeeded 4 ms, …"   jq -r -f step-times.jq JOB
def t: (.[0:19] + "Z" | fromdateiso8601) + ((.[20:23] | tonumber) / 1000);
[.steps[] | "\(.name) \(.state)" + (if .started_at and .finished_at
  then " \(((.finished_at | t) - (.started_at | t)) * 1000 | round) ms" else "" end)] | join(", ")
