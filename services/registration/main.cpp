// seampath-registration: the registration service (DESIGN.md §5, default port 8083).
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(argc, argv, "registration", 8083, {}, {});
}
