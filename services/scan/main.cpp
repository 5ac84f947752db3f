// seampath-scan: the scan service (DESIGN.md §5, default port 8082).
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(argc, argv, "scan", 8082, {}, {});
}
