#pragma once
// The one place where cad core errors become HTTP problems.
#include <string_view>

#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/path/tool_frames.hpp"
#include "seampath/cad/visible_surface.hpp"
#include "seampath/http/message.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::cad_api {

http::Response problem_for(const mesh::LoadError& e);
// `list` is the request array the index refers to ("/rays" or "/points").
http::Response problem_for(const path::PathError& e, std::string_view list);
http::Response problem_for(const cad::VisibilityError& e);
using http::field_problem;  // a 422 for one field, e.g. a zero-length ray direction

}  // namespace seampath::cad_api
