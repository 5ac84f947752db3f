// seampath-workpiece: writes the sample workpiece and its demo cell (millimetres).
//   seampath-workpiece tjoint [--web-tilt-deg D] [--web-skew-deg D] OUT.ply   the part as a PLY mesh
//   seampath-workpiece cell [--deformed] OUT.json                              the demo cell (demo_cell.hpp)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "seampath/cloud/ply_writer.hpp"
#include "seampath/workpiece/demo_cell.hpp"
#include "seampath/workpiece/tjoint.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: seampath-workpiece tjoint [--web-tilt-deg D] [--web-skew-deg D] OUT.ply\n"
               "       seampath-workpiece cell [--deformed] OUT.json\n");
  return 2;
}

bool number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == 0 && std::isfinite(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string kind = argv[1], out = argv[argc - 1];
  seampath::workpiece::TJointOptions part;
  bool deformed = false;
  for (int i = 2; i < argc - 1; ++i) {
    const std::string flag = argv[i];
    if (kind == "tjoint" && (flag == "--web-tilt-deg" || flag == "--web-skew-deg") && i + 1 < argc - 1) {
      if (!number(argv[++i], flag == "--web-tilt-deg" ? part.web_tilt_deg : part.web_skew_deg)) return usage();
    } else if (kind == "cell" && flag == "--deformed") {
      deformed = true;
    } else {
      return usage();
    }
  }
  std::string bytes;
  if (kind == "tjoint") bytes = seampath::cloud::encode_ply(seampath::workpiece::tjoint_mesh(part));
  else if (kind == "cell") bytes = seampath::workpiece::to_json(seampath::workpiece::tjoint_demo_cell(deformed)).dump(2) + "\n";
  else return usage();
  std::ofstream file(out, std::ios::binary);
  file << bytes;
  if (!file.flush()) {
    std::fprintf(stderr, "seampath-workpiece: cannot write %s\n", out.c_str());
    return 1;
  }
  return 0;
}
