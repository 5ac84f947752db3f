// seampath-export: the export service (DESIGN.md §5, default port 8084).
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(argc, argv, "export", 8084, {}, {});
}
