// Surfel reduction of a dense scan (see surfels.hpp). A surfel is keyed by (voxel, normal bin):
// the bin is the cell of the normal on a cube map, 3 × 3 cells per face (54 bins, ≲ 40° wide),
// so two faces more than ~40° apart never share a surfel, and the grouping does not depend on the
// order of the points (hence not on the thread count either, up to the rounding of the sums). A
// face whose normal lies on a bin border splits into two surfels per voxel: harmless, both are
// planes of that face. The tables are open-addressed (linear probing); an organised scan's
// consecutive points mostly share a key, so the last key is looked up once per run.
#include "surfels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "parallel.hpp"

namespace seampath::registration::detail {
namespace {

using geom::Vec3;

constexpr int kAxisBits = 19;  // per voxel axis; the 6 bits above hold the normal bin
constexpr std::uint64_t kAxisMax = (std::uint64_t{1} << kAxisBits) - 1;
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no key has bit 63 set
// kSurfelPointsPerThread (surfels.hpp) is 8M, so below that the reduction runs on one thread: on
// this project's VM two threads, each with its own table, ran 4–5× slower than one in most runs
// (1M points: 85–115 ms with both cores busy against 25–33 ms on one; no page faults, no shared
// counters, cause not found) and saved at most 7 ms when they did not.

int normal_bin(const Vec3& n) {
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  const int axis = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
  constexpr int kNext[3][2] = {{1, 2}, {2, 0}, {0, 1}};
  const double a = n[axis];
  const double third = std::abs(a) / 3;  // the other coordinates over the dominant one vs ±1/3
  auto cell = [&](int k) {
    const double u = n[kNext[axis][k]];
    return u < -third ? 0 : (u > third ? 2 : 1);
  };
  return (2 * axis + (a < 0 ? 1 : 0)) * 9 + cell(0) * 3 + cell(1);
}

struct Grid {
  Vec3 origin;
  double inv_cell;
  [[nodiscard]] std::uint64_t cell(const Vec3& p) const {
    const Vec3 g = (p - origin) * inv_cell;
    auto axis = [](double v) { return std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(v, 0.0)), kAxisMax); };
    return axis(g.x()) | axis(g.y()) << kAxisBits | axis(g.z()) << (2 * kAxisBits);
  }
};

// Sums of points and normals per key, kept in the order their keys first came: an organised
// scan's surfels then come out band by band of its image, close in memory where close in space.
class SurfelTable {
 public:
  explicit SurfelTable(std::size_t expected) {
    resize(std::bit_ceil(std::max<std::size_t>(64, 2 * expected)));
    sums_.reserve(expected);
  }

  void add(std::uint64_t key, const Vec3& p, const Vec3& n, std::uint32_t count = 1) {
    if (key != last_key_) {
      // A small direct-mapped cache in front of the table: an organised scan's next image row
      // revisits the voxels of the last, which it then finds in L1 instead of the table.
      const std::size_t c = (key ^ key >> kAxisBits ^ key >> (2 * kAxisBits) ^ key >> (3 * kAxisBits)) & (kCache - 1);
      if (cache_keys_[c] != key) cache_keys_[c] = key, cache_sums_[c] = static_cast<std::uint32_t>(sum_of(key));
      last_sum_ = cache_sums_[c];
      last_key_ = key;
    }
    Sum& s = sums_[last_sum_];
    s.point += p, s.normal += n, s.count += count;
  }

  void merge(const SurfelTable& other) {
    for (const Sum& s : other.sums_) add(s.key, s.point, s.normal, s.count);
  }

  [[nodiscard]] std::size_t size() const { return sums_.size(); }

  [[nodiscard]] geom::PointCloud surfels() const {
    geom::PointCloud out;
    out.points.reserve(sums_.size()), out.normals.reserve(sums_.size());
    for (const Sum& s : sums_) {
      out.points.push_back(s.point / static_cast<double>(s.count));
      out.normals.push_back(s.normal.normalized());  // one bin: the sum is ≥ ~0.7 × count long
    }
    return out;
  }

 private:
  struct Sum {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::Zero();
    std::uint64_t key = kEmpty;
    std::uint32_t count = 0;
  };

  static std::size_t hash(std::uint64_t key, std::size_t mask) {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
  }

  std::size_t sum_of(std::uint64_t key) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(key, mask);; i = (i + 1) & mask) {
      if (slots_[i].key == key) return slots_[i].sum;
      if (slots_[i].key != kEmpty) continue;
      if (2 * (sums_.size() + 1) > slots_.size()) {  // keep the load ≤ 1/2
        resize(2 * slots_.size());
        return sum_of(key);
      }
      slots_[i] = Slot{key, static_cast<std::uint32_t>(sums_.size())};
      sums_.push_back(Sum{Vec3::Zero(), Vec3::Zero(), key, 0});
      return slots_[i].sum;
    }
  }

  void resize(std::size_t capacity) {
    slots_.assign(capacity, Slot{});
    const std::size_t mask = capacity - 1;
    for (std::size_t k = 0; k < sums_.size(); ++k) {
      std::size_t j = hash(sums_[k].key, mask);
      while (slots_[j].key != kEmpty) j = (j + 1) & mask;
      slots_[j] = Slot{sums_[k].key, static_cast<std::uint32_t>(k)};
    }
  }

  struct Slot {  // key and index side by side: one cache miss per probe, not two
    std::uint64_t key = kEmpty;
    std::uint32_t sum = 0;
  };
  std::vector<Slot> slots_;
  std::vector<Sum> sums_;
  std::uint64_t last_key_ = kEmpty;
  std::size_t last_sum_ = 0;
  static constexpr std::size_t kCache = 4096;
  std::vector<std::uint64_t> cache_keys_ = std::vector<std::uint64_t>(kCache, kEmpty);
  std::vector<std::uint32_t> cache_sums_ = std::vector<std::uint32_t>(kCache, 0);
};

}  // namespace

double surfel_voxel_mm(const geom::Aabb& box, const std::vector<Vec3>& points, double points_per_surfel) {
  const double extent = box.empty() ? 0.0 : box.extent().maxCoeff();
  if (!(extent > 0) || points.empty()) return 0;
  // Cells of 1/64 of the extent: on a scan of ≥ 100k points a cell the surface crosses holds
  // dozens of points, so a sample of ~65k of them (every k-th, k ≤ 16) finds nearly all cells.
  const double cell = extent / 64;
  const Grid grid{box.min, 1 / cell};
  const std::size_t stride = std::clamp<std::size_t>(points.size() / 65536, 1, 16);
  SurfelTable occupied(points.size() / stride / 16);
  for (std::size_t i = 0; i < points.size(); i += stride) occupied.add(grid.cell(points[i]), Vec3::Zero(), Vec3::Zero());
  // A plane crosses 1.5 cells per cell area on average over its orientations (|nx|+|ny|+|nz|).
  const double area = static_cast<double>(occupied.size()) * cell * cell / 1.5;
  return std::sqrt(std::max(points_per_surfel, 1.0) * area / static_cast<double>(points.size()));
}

geom::PointCloud reduce_to_surfels(const geom::PointCloud& scan, const geom::Aabb& box, double voxel_mm, unsigned threads,
                                   std::size_t points_per_thread) {
  // At most 2^19 − 1 cells an axis (the key's bits): a scan kilometres wide gets a coarser grid.
  const double cell = std::max(voxel_mm, box.extent().maxCoeff() / static_cast<double>(kAxisMax));
  const Grid grid{box.min, 1 / cell};
  const std::size_t n = scan.points.size();
  const unsigned chunks = parallel::resolve_threads(threads, n, std::max<std::size_t>(points_per_thread, 1));
  std::vector<SurfelTable> tables;
  tables.reserve(chunks);
  for (unsigned k = 0; k < chunks; ++k) tables.emplace_back(n / chunks / 4);
  parallel::parallel_chunks(n, chunks, 1, [&](unsigned k, std::size_t b, std::size_t e) {
    SurfelTable& t = tables[k];
    for (std::size_t i = b; i < e; ++i) {
      const Vec3& p = scan.points[i];
      const Vec3& nrm = scan.normals[i];
      t.add(grid.cell(p) | static_cast<std::uint64_t>(normal_bin(nrm)) << (3 * kAxisBits), p, nrm);
    }
  });
  for (unsigned k = 1; k < chunks; ++k) tables[0].merge(tables[k]);
  return tables[0].surfels();
}

}  // namespace seampath::registration::detail
