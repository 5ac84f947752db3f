#include "problems.hpp"

#include <algorithm>

#include "seampath/http/problem.hpp"

namespace seampath::registration_api {

std::string pointer_for(std::string_view field, std::string_view scan_pointer) {
  auto head_is = [&](std::string_view head) {
    return field.starts_with(head) && (field.size() == head.size() || field[head.size()] == '.' || field[head.size()] == '[');
  };
  if (head_is("cad_sample")) return "/cad_sample";
  if (head_is("scan")) return std::string(scan_pointer);
  if (head_is("initial_transform")) return "/initial_transform";
  if (head_is("control_points")) {  // control_points[k] or control_points[k].u
    std::string out = "/control_points";
    for (char c : field.substr(std::string_view("control_points").size())) {
      if (c == '[' || c == '.') out += '/';
      else if (c != ']') out += c;
    }
    return out;
  }
  for (std::string_view option : {"max_iterations", "max_correspondence_mm", "kernel_scale_mm"})
    if (field == option) return "/options/" + std::string(option);
  if (field == "epsilon") return "/options";
  if (field == "gate_mm") return "/residual_gate_mm";
  if (field == "search_mm") return "/control_point_search_mm";
  return "";  // a core-internal field: the request as a whole
}

http::Response problem_for(const registration::Error& error, std::string_view scan_pointer) {
  std::string code = registration::to_string(error.code);
  std::replace(code.begin(), code.end(), '_', '-');
  http::Problem p;
  p.status = 422;
  p.type = "urn:seampath:problem:" + code;
  p.detail = error.message;
  p.errors.push_back({pointer_for(error.field, scan_pointer), error.message});
  return http::problem_response(p);
}

}  // namespace seampath::registration_api
