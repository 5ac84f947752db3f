// Contract of the orchestrator's jobs API (DESIGN.md §5, issue 7 points 1 and 3) against fake
// cad, scan, registration and export services: a job runs to its result, requests are
// validated (schema and artifacts), idempotency keys, listing, events, tokens and roles.
#include <fstream>
#include <set>

#include "orchestrator_jobs_fixture.hpp"

namespace seampath::contract {
namespace {

TEST_F(OrchestratorJobs, JobRunsToSucceededWithTheResultOfDesignSection5) {
  start();
  const auto request = job_request();
  const std::string id = submit_ok(request);
  auto j = wait_final(id);
  ASSERT_EQ(j["state"], "succeeded") << j.dump(2);
  EXPECT_FALSE(j["started_at"].get<std::string>().empty());
  EXPECT_FALSE(j["finished_at"].get<std::string>().empty());
  const auto& r = j["result"];
  EXPECT_EQ(r["verdict"], "proceed");
  EXPECT_EQ(r["global_rmse_mm"], 0.12);
  EXPECT_EQ(r["local_rmse_mm"], 0.1);
  EXPECT_EQ(r["transform"][0][3], 1);
  ASSERT_EQ(r["control_points"].size(), 2u);
  const auto& cp = r["control_points"][1];
  EXPECT_EQ(cp["cad"], nlohmann::json({10.0, 0.0, 10.0}));
  EXPECT_EQ(cp["registered"], nlohmann::json({11.0, 0.0, 10.0}));
  EXPECT_EQ(cp["translated"], nlohmann::json({11.0, 0.0, 9.9}));
  EXPECT_EQ(cp["deviation_mm"], 0.1);
  EXPECT_NEAR(cp["approach"][2].get<double>(), 49.9, 1e-9);  // moved with the weld point
  EXPECT_EQ(r["programs"]["rapid"], fake_id('7'));
  EXPECT_EQ(r["programs"]["krl_dat"], fake_id('9'));

  std::vector<std::string> names;
  for (const auto& s : j["steps"]) {
    names.push_back(s["name"]);
    EXPECT_EQ(s["state"], "succeeded") << s.dump();
    EXPECT_EQ(s["attempt"], 1);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"load_mesh", "path", "visible", "scan_0", "verify", "export"}));
  EXPECT_EQ(step(j, "visible")["artifacts"]["cloud"], fake_id('1'));
  EXPECT_EQ(step(j, "scan_0")["artifacts"]["mesh"], fake_id('3'));
  EXPECT_EQ(step(j, "export")["artifacts"]["rapid"], fake_id('7'));

  // What the services were asked: the CAD with its units, the job's rays, the scanner's camera
  // as the view (projector as second centre), the verify inputs and the export block.
  // Each request is valid against the receiving service's own schema.
  EXPECT_EQ(cell_.cad.last("/v1/meshes"), request["cad"]);
  EXPECT_TRUE(matches_schema(cell_.cad.last("/v1/meshes").dump(), "cad-mesh-request.schema.json"));
  EXPECT_EQ(cell_.cad.last("/v1/meshes/{id}/path")["rays"], request["path"]["rays"]);
  EXPECT_FALSE(cell_.cad.last("/v1/meshes/{id}/path").contains("surface"));  // the CAD's triangles
  EXPECT_TRUE(matches_schema(cell_.cad.last("/v1/meshes/{id}/path").dump(), "cad-path-request.schema.json"));
  const auto visible = cell_.cad.last("/v1/meshes/{id}/visible");
  EXPECT_TRUE(matches_schema(visible.dump(), "cad-visible-request.schema.json"));
  const auto& camera = visible["view"]["perspective"];
  EXPECT_EQ(camera["fx"], 1000.0);  // 1 / P
  EXPECT_EQ(camera["cx"], 640.0);
  // robot_pose: 180° about y at z = 500; camera centre (Dp, 0, Ds) = (400, 0, 100) in S → (−400, 0, 400).
  EXPECT_NEAR(camera["pose"]["position"][0].get<double>(), -400, 1e-9);
  EXPECT_NEAR(camera["pose"]["position"][2].get<double>(), 400, 1e-9);
  EXPECT_NEAR(visible["second_centre"][2].get<double>(), 500, 1e-9);  // projector (400, 0, 0) → (−400, 0, 500)
  EXPECT_EQ(camera["near_mm"], 250);  // the calibration's depth range
  EXPECT_EQ(camera["far_mm"], 450);
  EXPECT_FALSE(visible.contains("more_views"));  // one image scan
  // The path's control points, each as its weld point p2 and approach point p1.
  EXPECT_EQ(visible["points"], nlohmann::json({{{"weld", {0.0, 0.0, 10.0}}, {"approach", {0.0, 0.0, 50.0}}},
                                               {{"weld", {10.0, 0.0, 10.0}}, {"approach", {10.0, 0.0, 50.0}}}}));
  EXPECT_TRUE(matches_schema(cell_.scan.last("/v1/scans/decode").dump(), "scan-decode-request.schema.json"));
  const auto verify = cell_.registration.last("/v1/verify");
  EXPECT_TRUE(matches_schema(verify.dump(), "registration-verify-request.schema.json"));
  EXPECT_EQ(verify["cad_sample"], fake_id('1'));
  EXPECT_EQ(verify["scan"], nlohmann::json({{"cloud", fake_id('2')}}));  // the scan's points, not its mesh
  EXPECT_EQ(verify["thresholds"]["local_rmse_mm"], 0.5);
  EXPECT_EQ(verify["control_points"].size(), 2u);
  // The visible step's states go on to verify.
  EXPECT_EQ(verify["control_point_visibility"], nlohmann::json({"visible", "occluded"}));
  const auto exported = cell_.exporter.last("/v1/programs");
  EXPECT_TRUE(matches_schema(exported.dump(), "export-programs-request.schema.json"));
  EXPECT_EQ(exported["settings"]["program"], "tee");
  EXPECT_EQ(cell_.exporter.last_request_id("/v1/programs"), id + ".export");  // traceable in its log
  EXPECT_EQ(exported["formats"], request["export"]["formats"]);
  ASSERT_EQ(exported["path"].size(), 2u);
  EXPECT_EQ(exported["path"][0]["weld"]["position"], nlohmann::json({1.0, 0.0, 9.9}));
}

TEST_F(OrchestratorJobs, FlaggedJobExportsNothing) {
  cell_.verdict = "flagged";
  start();
  auto j = wait_final(submit_ok(job_request()));
  EXPECT_EQ(j["state"], "flagged");
  EXPECT_EQ(j["result"]["verdict"], "flagged");
  ASSERT_EQ(j["result"]["reasons"].size(), 1u);
  EXPECT_EQ(j["result"]["reasons"][0]["threshold"], "local_rmse_mm");
  EXPECT_TRUE(j["result"]["programs"].empty());
  EXPECT_EQ(step(j, "export")["state"], "skipped");
  EXPECT_EQ(cell_.exporter.calls("/v1/programs"), 0);
}

TEST_F(OrchestratorJobs, SeveralScansAreMergedAndOnlineModePicksOnTheScan) {
  start();
  auto request = job_request();
  request["scans"].push_back(request["scans"][0]);
  auto j = wait_final(submit_ok(request));
  EXPECT_EQ(j["state"], "succeeded");
  EXPECT_EQ(cell_.scan.last("/v1/scans/merge")["patches"].size(), 2u);
  EXPECT_EQ(cell_.scan.last("/v1/scans/merge")["voxel_mm"], 0);  // every view's points kept
  EXPECT_EQ(cell_.registration.last("/v1/verify")["scan"], nlohmann::json({{"cloud", fake_id('4')}}));  // the merged cloud
  // The union of both scanners' views: the second as more_views, the states on to verify.
  const auto visible = cell_.cad.last("/v1/meshes/{id}/visible");
  ASSERT_EQ(visible["more_views"].size(), 1u) << visible.dump();
  EXPECT_EQ(visible["more_views"][0]["view"], visible["view"]);  // the same scan twice, the same camera
  EXPECT_EQ(cell_.registration.last("/v1/verify")["control_point_visibility"], nlohmann::json({"visible", "occluded"}));
  auto gridded = request;
  gridded["merge"] = {{"voxel_mm", 2}};  // the job's own grid wins
  EXPECT_EQ(wait_final(submit_ok(gridded))["state"], "succeeded");
  EXPECT_EQ(cell_.scan.last("/v1/scans/merge")["voxel_mm"], 2);

  request.erase("cad");
  auto online = wait_final(submit_ok(request));
  EXPECT_EQ(online["state"], "succeeded");
  EXPECT_EQ(online["result"]["mode"], "online");
  EXPECT_EQ(step(online, "load_scan_mesh")["state"], "succeeded");
  EXPECT_EQ(cell_.cad.last("/v1/meshes")["artifact"], fake_id('3'));  // the scanned mesh
  EXPECT_EQ(step(online, "verify"), nullptr);
  // Picked on the scan's points (a stripe mesh has no triangles at the seam), unless the job says.
  const auto picked = cell_.cad.last("/v1/meshes/{id}/path");
  EXPECT_EQ(picked["surface"], "points");
  EXPECT_EQ(picked["rays"], request["path"]["rays"]);
  EXPECT_TRUE(matches_schema(picked.dump(), "cad-path-request.schema.json"));
  request["path"]["surface"] = "triangles";
  EXPECT_EQ(wait_final(submit_ok(request))["state"], "succeeded");
  EXPECT_EQ(cell_.cad.last("/v1/meshes/{id}/path")["surface"], "triangles");
}

TEST_F(OrchestratorJobs, InvalidRequestsAreRefusedWithPointers) {
  start();
  auto good = job_request();
  auto missing = good;
  missing["cad"]["artifact"] = fake_id('e');
  missing["scans"][0]["image"] = fake_id('f');
  auto r = submit(missing);
  ASSERT_TRUE(is_problem(r, 422));
  auto p = nlohmann::json::parse(r.body);
  ASSERT_EQ(p["errors"].size(), 2u);
  EXPECT_EQ(p["errors"][0]["pointer"], "/cad/artifact");
  EXPECT_EQ(p["errors"][1]["pointer"], "/scans/0/image");

  auto no_path = good;
  no_path.erase("path");
  EXPECT_TRUE(is_problem(submit(no_path), 422));
  auto bad_threshold = good;
  bad_threshold["thresholds"]["global_rmse_mm"] = -1;
  r = submit(bad_threshold);
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/thresholds/global_rmse_mm");
  for (const double clearance : {0.0, -5.0, 1e6}) {  // the approach clearance must be positive and bounded
    auto bad_clearance = good;
    bad_clearance["path"]["approach"] = {{"clearance_mm", clearance}};
    r = submit(bad_clearance);
    ASSERT_TRUE(is_problem(r, 422)) << clearance;
    EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/path/approach/clearance_mm");
  }
  auto clouds_only = good;
  clouds_only["scans"] = {{{"cloud", good["cad"]["artifact"]}}};
  r = submit(clouds_only);
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/view");

  // The pass-through blocks are checked against the services' own request schemas.
  auto typo = good;
  typo["export"]["settings"] = {{"programme", "x"}};
  typo["registration"] = {{"method", "point_to_curve"}};
  r = submit(typo);
  ASSERT_TRUE(is_problem(r, 422));
  p = nlohmann::json::parse(r.body);
  std::set<std::string> pointers;
  for (const auto& e : p["errors"]) pointers.insert(e["pointer"].get<std::string>());
  EXPECT_TRUE(pointers.contains("/registration/method")) << r.body;
  EXPECT_TRUE(pointers.contains("/export/settings/programme")) << r.body;

  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs", "{not json"), 400));
  http::Headers text;
  text.set("content-type", "text/plain");
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs", good.dump(), text), 415));
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs").body)["jobs"].size(), 0u);  // nothing was stored
}

TEST_F(OrchestratorJobs, IdempotencyKeyReturnsTheSameJob) {
  start();
  const auto request = job_request();
  http::Headers key;
  key.set("idempotency-key", "cell-7-part-42");
  auto first = submit(request, key);
  ASSERT_EQ(first.status, 202u) << first.body;
  auto again = submit(request, key);
  ASSERT_EQ(again.status, 202u);
  EXPECT_EQ(nlohmann::json::parse(again.body)["id"], nlohmann::json::parse(first.body)["id"]);
  EXPECT_EQ(again.headers.get("idempotent-replayed"), "true");
  EXPECT_EQ(again.headers.get("location"), first.headers.get("location"));
  auto other = request;
  other["label"] = "another part";
  EXPECT_TRUE(is_problem(submit(other, key), 422));
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs").body)["jobs"].size(), 1u);
  EXPECT_EQ(job(nlohmann::json::parse(first.body)["id"])["idempotency_key"], "cell-7-part-42");
}

TEST_F(OrchestratorJobs, UnknownJobsAre404) {
  start();
  const std::string unknown(32, 'f');
  EXPECT_TRUE(is_problem(get("/v1/jobs/" + unknown), 404));
  EXPECT_TRUE(is_problem(get("/v1/jobs/not-a-job-id"), 404));
  EXPECT_TRUE(is_problem(get("/v1/jobs/" + unknown + "/events"), 404));
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs/" + unknown + "/cancel"), 404));
}

TEST_F(OrchestratorJobs, OversizedJobBodyIs413) {
  start();
  const std::string body = "{\"label\": \"" + std::string(17u << 20, 'x') + "\"}";  // over the 16 MiB limit
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs", body), 413));
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs").body)["jobs"].size(), 0u);
}

TEST_F(OrchestratorJobs, ListFiltersAndPages) {
  start();
  std::vector<std::string> ids;
  const auto request = job_request();
  for (int i = 0; i < 3; ++i) ids.push_back(submit_ok(request));
  for (const auto& id : ids) wait_final(id);
  auto r = get("/v1/jobs?limit=2");
  ASSERT_EQ(r.status, 200u);
  EXPECT_TRUE(matches_schema(r.body, "job-list.schema.json"));
  auto page = nlohmann::json::parse(r.body);
  ASSERT_EQ(page["jobs"].size(), 2u);
  EXPECT_EQ(page["jobs"][0]["id"], ids[2]);  // newest first
  EXPECT_EQ(page["jobs"][0]["verdict"], "proceed");
  auto next = nlohmann::json::parse(get("/v1/jobs?limit=2&cursor=" + page["next_cursor"].get<std::string>()).body);
  ASSERT_EQ(next["jobs"].size(), 1u);
  EXPECT_EQ(next["jobs"][0]["id"], ids[0]);
  EXPECT_FALSE(next.contains("next_cursor"));
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs?state=succeeded").body)["jobs"].size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs?state=failed").body)["jobs"].size(), 0u);
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs?since=2999-01-01T00:00:00Z").body)["jobs"].size(), 0u);
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs?since=2000-01-01T00:00:00Z").body)["jobs"].size(), 3u);
  EXPECT_TRUE(is_problem(get("/v1/jobs?state=done"), 400));
  EXPECT_TRUE(is_problem(get("/v1/jobs?since=yesterday"), 400));
  EXPECT_TRUE(is_problem(get("/v1/jobs?limit=0"), 400));
}

TEST_F(OrchestratorJobs, EventsStreamStepTransitionsAsServerSentEvents) {
  start();
  const std::string id = submit_ok(job_request());
  wait_final(id);
  auto r = get("/v1/jobs/" + id + "/events");
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_EQ(r.headers.get("content-type"), "text/event-stream");
  EXPECT_TRUE(r.body.starts_with("retry: 1000\n\n"));
  // Parse the stream: every event has an increasing id, a type and a JSON data line.
  std::int64_t last = 0;
  int steps_succeeded = 0;
  std::string final_state;
  std::size_t pos = r.body.find("\n\n") + 2;
  while (pos < r.body.size()) {
    const std::size_t end = r.body.find("\n\n", pos);
    ASSERT_NE(end, std::string::npos);
    const std::string block = r.body.substr(pos, end - pos);
    pos = end + 2;
    ASSERT_TRUE(block.starts_with("id: ")) << block;
    const std::int64_t seq = std::stoll(block.substr(4));
    EXPECT_GT(seq, last);
    last = seq;
    const std::string data = block.substr(block.find("data: ") + 6);
    EXPECT_TRUE(matches_schema(data, "job-event.schema.json"));
    auto d = nlohmann::json::parse(data);
    if (block.find("event: step") != std::string::npos && d["state"] == "succeeded") ++steps_succeeded;
    if (block.find("event: job") != std::string::npos) final_state = d["state"];
  }
  EXPECT_EQ(steps_succeeded, 6);
  EXPECT_EQ(final_state, "succeeded");
  // Everything delivered and the job finished: 204 tells EventSource to stop.
  http::Headers h;
  h.set("last-event-id", std::to_string(last));
  EXPECT_EQ(call(http::Method::get, "/v1/jobs/" + id + "/events", {}, h).status, 204u);
  // The middle of the stream: events after a given id only.
  auto tail = get("/v1/jobs/" + id + "/events?after=" + std::to_string(last - 1));
  EXPECT_EQ(tail.body.find("id: " + std::to_string(last - 1) + "\n"), std::string::npos);
  EXPECT_NE(tail.body.find("id: " + std::to_string(last) + "\n"), std::string::npos);
}

TEST_F(OrchestratorJobs, EventsWaitForTheNextTransition) {
  cell_.registration.delay_ms = 600;
  start();
  const std::string id = submit_ok(job_request());
  wait_step_running(id, "verify");
  auto seen = get("/v1/jobs/" + id + "/events");
  const std::size_t last_id = seen.body.rfind("id: ");
  const std::string last = seen.body.substr(last_id + 4, seen.body.find('\n', last_id) - last_id - 4);
  const auto t0 = std::chrono::steady_clock::now();
  http::Headers h;
  h.set("last-event-id", last);
  auto next = call(http::Method::get, "/v1/jobs/" + id + "/events", {}, h);
  const auto waited = std::chrono::steady_clock::now() - t0;
  ASSERT_EQ(next.status, 200u);
  EXPECT_NE(next.body.find("\"step\":\"verify\""), std::string::npos) << next.body;
  EXPECT_GT(waited, std::chrono::milliseconds(100));  // it waited for verify to finish
  wait_final(id);
}

TEST_F(OrchestratorJobs, TokensAndRoles) {
  std::ofstream(dir_.string() + ".tokens") << "# token role\nop-secret operator\nview-secret viewer\n";
  start({"--tokens-file", dir_.string() + ".tokens"});
  EXPECT_EQ(get("/healthz").status, 200u);  // open
  auto none = get("/v1/jobs");
  EXPECT_TRUE(is_problem(none, 401));
  EXPECT_EQ(none.headers.get("www-authenticate"), "Bearer");
  token_ = "wrong";
  EXPECT_TRUE(is_problem(get("/v1/jobs"), 401));
  token_ = "op-secret";
  const auto request = job_request();  // an operator uploads
  token_ = "view-secret";
  EXPECT_EQ(get("/v1/jobs").status, 200u);
  auto denied = submit(request);
  EXPECT_TRUE(is_problem(denied, 403));
  http::Headers stl;
  stl.set("content-type", "model/stl");
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/artifacts", "x", stl), 403));
  token_ = "op-secret";
  const std::string id = submit_ok(request);
  token_ = "view-secret";
  EXPECT_EQ(get("/v1/jobs/" + id).status, 200u);
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs/" + id + "/cancel"), 403));
  token_ = "op-secret";
  wait_final(id);
  std::filesystem::remove(dir_.string() + ".tokens");
}

TEST_F(OrchestratorJobs, OpenApiDocumentsTheJobRoutes) {
  start();
  auto doc = nlohmann::json::parse(get("/openapi.json").body);
  for (const char* path : {"/v1/jobs", "/v1/jobs/{id}", "/v1/jobs/{id}/events", "/v1/jobs/{id}/cancel"}) {
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  }
  EXPECT_TRUE(doc["components"]["schemas"].contains("job.schema.json") ||
              doc.dump().find("Job result") != std::string::npos);
}

}  // namespace
}  // namespace seampath::contract
