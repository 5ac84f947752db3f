#include "cad_problems.hpp"

#include "seampath/http/problem.hpp"

namespace seampath::cad_api {

http::Response problem_for(const mesh::LoadError& e) {
  using C = mesh::LoadErrorCode;
  switch (e.code) {
    case C::empty_input: return http::problem_response(400, "The mesh is empty: " + e.message);
    case C::unsupported_format: return http::problem_response(415, e.message);
    case C::too_many_triangles: return http::problem_response(413, e.message);
    case C::parse_error:
    case C::no_triangles:
    case C::non_finite: break;
  }
  http::Problem p;
  p.status = 422;
  p.type = "urn:seampath:problem:invalid-mesh";
  p.detail = e.message;
  return http::problem_response(p);
}

http::Response problem_for(const path::PathError& e, std::string_view list) {
  std::string pointer(list);
  pointer += '/';
  pointer += std::to_string(e.index);
  return field_problem(std::move(pointer), e.message);
}

http::Response problem_for(const cad::VisibilityError& e) {
  switch (e.code) {
    case cad::VisibilityErrorCode::invalid_view:  // e.view: 0 = view, k = more_views[k − 1]
      return field_problem(e.view ? "/more_views/" + std::to_string(e.view - 1) + "/view" : std::string("/view"), e.message);
    case cad::VisibilityErrorCode::invalid_options: return field_problem("", e.message);
    case cad::VisibilityErrorCode::invalid_point: return field_problem("/points/" + std::to_string(e.point), e.message);
    case cad::VisibilityErrorCode::nothing_visible: break;
  }
  return http::problem_response(422, e.message);
}

}  // namespace seampath::cad_api
