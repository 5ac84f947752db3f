seampath_library(seampath_http
  SOURCES src/message.cpp src/problem.cpp src/router.cpp src/metrics.cpp src/server.cpp src/bearer_auth.cpp src/client.cpp src/byte_range.cpp
  PUBLIC_DEPS seampath_json tl::expected Threads::Threads
  PRIVATE_DEPS Boost::system nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(seampath_http PRIVATE BOOST_ASIO_NO_DEPRECATED)
