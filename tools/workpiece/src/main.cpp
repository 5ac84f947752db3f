// seampath-workpiece: writes a sample workpiece as a binary PLY mesh (millimetres).
//   seampath-workpiece tjoint [--web-tilt-deg D] OUT.ply
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "seampath/geometry/ply.hpp"
#include "seampath/workpiece/tjoint.hpp"

int main(int argc, char** argv) {
  seampath::workpiece::TJointOptions options;
  std::string kind, out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--web-tilt-deg") && i + 1 < argc) {
      char* end = nullptr;
      options.web_tilt_deg = std::strtod(argv[++i], &end);
      if (*end) {
        std::fprintf(stderr, "seampath-workpiece: --web-tilt-deg needs a number\n");
        return 2;
      }
    } else if (kind.empty()) {
      kind = argv[i];
    } else if (out.empty()) {
      out = argv[i];
    } else {
      kind.clear();
      break;
    }
  }
  if (kind != "tjoint" || out.empty()) {
    std::fprintf(stderr, "usage: seampath-workpiece tjoint [--web-tilt-deg D] OUT.ply\n");
    return 2;
  }
  std::ofstream file(out, std::ios::binary);
  file << seampath::geom::encode_ply(seampath::workpiece::tjoint_mesh(options));
  if (!file.flush()) {
    std::fprintf(stderr, "seampath-workpiece: cannot write %s\n", out.c_str());
    return 1;
  }
  return 0;
}
