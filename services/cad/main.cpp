// seampath-cad: the cad service (DESIGN.md §5, default port 8081).
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(argc, argv, "cad", 8081, {});
}
