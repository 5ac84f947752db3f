// export_programs: validate, plan once, run the writers asked for, summarise.
#include <algorithm>
#include <cmath>

#include "names.hpp"
#include "plan.hpp"
#include "seampath/export/program.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

ExportSummary summarise(const ExportRequest& r, const Plan& plan) {
  ExportSummary s;
  s.control_points = r.control_points.size();
  s.moves = plan.moves.size();
  for (std::size_t i = 1; i < plan.moves.size(); ++i) {
    const Target& a = plan.targets[plan.moves[i - 1].target];
    const Target& b = plan.targets[plan.moves[i].target];
    const double d = (b.position_mm - a.position_mm).norm();
    s.path_length_mm += d;
    if (a.role == Role::weld && b.role == Role::weld) s.weld_length_mm += d;
  }
  s.weld_time_s = s.weld_length_mm / r.settings.speeds.weld;
  return s;
}

void add_warnings(const ExportRequest& r, std::vector<std::string>& warnings) {
  const Settings& s = r.settings;
  for (Format f : r.formats) {
    if (f == Format::krl && s.process)
      warnings.push_back("krl: arc on/off are marked by comments; program the ArcTech inline forms on the controller");
    if (f == Format::ls) {
      for (double v : {s.speeds.approach, s.speeds.weld, s.speeds.retreat})
        if (std::abs(v - std::max(1.0, std::round(v))) > 1e-9) {
          warnings.push_back("ls: FANUC takes whole mm/sec; speeds were rounded");
          break;
        }
    }
  }
}

}  // namespace

std::optional<Format> parse_format(const std::string& name) {
  if (name == "rapid") return Format::rapid;
  if (name == "krl") return Format::krl;
  if (name == "ls") return Format::ls;
  if (name == "xml") return Format::xml;
  if (name == "json") return Format::json;
  if (name == "csv") return Format::csv;
  return std::nullopt;
}

std::optional<SignedAxis> parse_axis(const std::string& name) {
  if (name.size() != 2 || (name[0] != '+' && name[0] != '-') || name[1] < 'x' || name[1] > 'z') return std::nullopt;
  return SignedAxis{name[1] - 'x', name[0] == '+' ? +1 : -1};
}

std::string axis_name(SignedAxis a) { return std::string(a.sign > 0 ? "+" : "-") + static_cast<char>('x' + a.axis); }

tl::expected<ExportResult, ExportError> export_programs(const ExportRequest& request) {
  if (auto error = validate(request)) return tl::unexpected(*error);
  const Plan plan = build_plan(request);
  const Settings& s = request.settings;
  ExportResult result;
  for (Format f : request.formats) {
    switch (f) {
      case Format::rapid: result.files.push_back({"rapid", s.module + ".mod", "text/x-rapid", write_rapid(plan, s)}); break;
      case Format::krl:
        result.files.push_back({"krl_src", s.program + ".src", "text/x-krl", write_krl_src(plan, s)});
        result.files.push_back({"krl_dat", s.program + ".dat", "text/x-krl", write_krl_dat(plan, s)});
        break;
      case Format::ls: result.files.push_back({"ls", upper(s.program) + ".LS", "text/x-fanuc-ls", write_ls(plan, s)}); break;
      case Format::xml: result.files.push_back({"xml", s.program + ".xml", "application/xml", write_xml(plan, s)}); break;
      case Format::json: result.files.push_back({"json", s.program + ".json", "application/json", write_json(plan, s)}); break;
      case Format::csv: result.files.push_back({"csv", s.program + ".csv", "text/csv", write_csv(plan, s)}); break;
    }
  }
  result.summary = summarise(request, plan);
  add_warnings(request, result.warnings);
  return result;
}

}  // namespace seampath::programs
