#pragma once
// Conversions between Beast messages and the transport-neutral Request/Response.
#include <boost/beast/http.hpp>

#include "seampath/http/message.hpp"

namespace seampath::http::detail {

template <class Fields>
Headers to_headers(const Fields& fields) {
  Headers h;
  for (const auto& f : fields) h.add(std::string(f.name_string()), std::string(f.value()));
  return h;
}

template <class Fields>
void copy_headers(const Headers& from, Fields& to) {
  for (const auto& [name, value] : from.all()) to.insert(name, value);
}

// Splits the target into path and query; false when the path is not valid percent-encoding.
inline bool split_target(Request& req) {
  std::string_view target = req.target;
  std::size_t q = target.find('?');
  auto path = percent_decode(target.substr(0, q), false);
  if (!path || path->empty() || path->front() != '/') return false;
  req.path = std::move(*path);
  if (q != std::string_view::npos) req.query = parse_query(target.substr(q + 1));
  return true;
}

inline Method from_verb(boost::beast::http::verb v) {
  return method_from_string(boost::beast::http::to_string(v).to_string());
}

}  // namespace seampath::http::detail
