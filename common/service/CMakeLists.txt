seampath_library(seampath_service
  SOURCES src/service.cpp src/json_request.cpp src/compute_service.cpp src/token_file.cpp
  PUBLIC_DEPS seampath_http seampath_json seampath_artifacts Boost::program_options nlohmann_json::nlohmann_json tl::expected
  PRIVATE_DEPS spdlog::spdlog seampath_memory)
target_compile_definitions(seampath_service PRIVATE SEAMPATH_VERSION="${PROJECT_VERSION}")
