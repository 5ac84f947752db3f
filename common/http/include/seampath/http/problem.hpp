#pragma once
// RFC 9457 problem details: the one way every service reports an error (DESIGN.md §2).
#include <string>
#include <vector>

#include "seampath/http/message.hpp"
#include "seampath/json/field_error.hpp"

namespace seampath::http {

using FieldProblem = json::FieldError;

struct Problem {
  unsigned status = 500;
  std::string title;
  std::string detail;
  std::string type = "about:blank";
  std::vector<FieldProblem> errors;
};

Response problem_response(const Problem& p);
Response problem_response(unsigned status, std::string detail, std::vector<FieldProblem> errors = {});

// A 422 validation problem naming one field (a JSON Pointer into the request body).
Response field_problem(std::string pointer, std::string message);

// The standard reason phrase of a status, used as the problem title.
std::string_view status_title(unsigned status);

}  // namespace seampath::http
