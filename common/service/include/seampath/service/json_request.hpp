#pragma once
// The one way a handler reads a JSON body: media type check (415), parse (400), schema (422).
#include <string_view>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/http/message.hpp"

namespace seampath::service {

tl::expected<nlohmann::json, http::Response> parse_json_request(const http::Request& req,
                                                                std::string_view schema);

// True when the Content-Type names application/json (parameters such as charset allowed).
bool is_json_media_type(std::string_view content_type);

// Serialises a response body; invalid UTF-8 in strings is replaced rather than thrown on.
http::Response json_ok(unsigned status, const nlohmann::json& body);

}  // namespace seampath::service
