// OccupancyMap over octomap::OcTree, its file I/O, clearance via dynamicEDT3D, voxel export,
// map quality against the scene and the raw-OctoMap insertion baseline.
#include "riskplan/mapping/occupancy_map.hpp"

#include <algorithm>
#include <bitset>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_set>

#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/files.hpp"
#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/sonar.hpp"
#include "parallel.hpp"

namespace riskplan::mapping {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// While alive, what is written to std::cerr is dropped: OctoMap's readers report there
/// ("Reading octree type OcTree", "Done (N nodes)") and riskplan's errors are one line of their own
/// (a failed read is a MapFileError). Loads take turns, since std::cerr is one stream.
class QuietCerr {
 public:
  QuietCerr() : lock_(mutex()), old_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~QuietCerr() { std::cerr.rdbuf(old_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::ostringstream sink_;
  std::streambuf* old_;
};

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string map_extension(const std::string& path, const char* what) {
  const std::string ext = extension(path);
  if (ext != ".bt" && ext != ".ot")
    throw std::invalid_argument(std::string(what) + " " + path + ": expected the extension .bt (binary free/occupied) or .ot (full log-odds)");
  return ext;
}

/// Relative slack on max range so that a hit at exactly max range (in float arithmetic inside
/// OctoMap) stays a hit, and the distance no-return beams are pushed beyond it.
double insert_max_range(double max_range) { return max_range * (1.0 + 1e-5); }

void check_scan(const SonarScan& scan) {
  if (scan.origins.rows() != static_cast<Eigen::Index>(scan.pings) ||
      scan.endpoints.rows() != static_cast<Eigen::Index>(scan.pings * scan.beams) || scan.status.size() != scan.pings * scan.beams)
    throw std::invalid_argument("insert_scan: inconsistent SonarScan arrays");
  if (!(scan.max_range_m > 0.0)) throw std::invalid_argument("insert_scan: the scan's max range must be > 0");
}

/// The point cloud insert_scan() gives OctoMap for ping p (into `cloud`, reusing its storage).
void ping_cloud(const SonarScan& scan, std::size_t p, double resolution, bool dropouts_as_free, octomap::Pointcloud& cloud) {
  const double beyond = insert_max_range(scan.max_range_m) + resolution;
  const Eigen::Vector3d o = scan.origins.row(static_cast<Eigen::Index>(p)).transpose();
  cloud.clear();
  cloud.reserve(scan.beams);
  for (std::size_t b = 0; b < scan.beams; ++b) {
    const std::size_t i = p * scan.beams + b;
    const Eigen::Vector3d e = scan.endpoints.row(static_cast<Eigen::Index>(i)).transpose();
    const auto st = static_cast<BeamStatus>(scan.status[i]);
    if (st == BeamStatus::Hit) {
      cloud.push_back(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z()));
      continue;
    }
    if (st != BeamStatus::NoReturn && !dropouts_as_free) continue;
    const Eigen::Vector3d d = e - o;
    const double len = d.norm();
    if (!(len > 0.0)) continue;
    const Eigen::Vector3d far = o + d * (beyond / len);
    cloud.push_back(static_cast<float>(far.x()), static_cast<float>(far.y()), static_cast<float>(far.z()));
  }
}

octomap::point3d to_point(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

/// The voxels one insertPointCloud(cloud, origin, max_range) call updates, computed exactly as
/// OctoMap's computeUpdate does without a bounding box (same order of insertion, so the same
/// sets): the voxels along each ray (up to max_range) free, endpoints within max_range occupied,
/// occupied winning.
struct PingKeys {
  octomap::KeySet free, occupied;
};

void ping_keys(const octomap::OcTree& tree, const octomap::Pointcloud& cloud, const octomap::point3d& origin, double max_range,
               octomap::KeyRay& ray, PingKeys& out) {
  out.free.clear();
  out.occupied.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const octomap::point3d& p = cloud[i];
    if ((p - origin).norm() <= max_range) {
      if (tree.computeRayKeys(origin, p, ray)) out.free.insert(ray.begin(), ray.end());
      octomap::OcTreeKey key;
      if (tree.coordToKeyChecked(p, key)) out.occupied.insert(key);
    } else {
      const octomap::point3d end = origin + (p - origin).normalized() * static_cast<float>(max_range);
      if (tree.computeRayKeys(origin, end, ray)) out.free.insert(ray.begin(), ray.end());
    }
  }
  for (auto it = out.free.begin(); it != out.free.end();) {
    if (out.occupied.count(*it)) it = out.free.erase(it);
    else ++it;
  }
}

/// What insertPointCloud does with the sets: free voxels first, then occupied ones.
void apply_keys(octomap::OcTree& tree, const PingKeys& keys) {
  for (const auto& k : keys.free) tree.updateNode(k, false);
  for (const auto& k : keys.occupied) tree.updateNode(k, true);
}

/// The header of an OctoMap file: what AbstractOcTree::readHeader reads, checked here so that
/// errors can say what was expected.
struct Header {
  std::string id;
  std::size_t size = 0;
  double res = 0.0;
  std::size_t data_offset = 0;  ///< where the node data starts (after the 'data' line)
};

Header read_header(const std::string& data, const std::string& path, bool binary) {
  const std::string expected_first = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  std::istringstream in(data);
  std::string line;
  std::getline(in, line);
  if (line.compare(0, expected_first.size(), expected_first) != 0)
    throw MapFileError(path, std::string("not an OctoMap ") + (binary ? ".bt" : ".ot") + " file: expected the first line '" +
                                 expected_first + "'");
  Header h;
  bool have_size = false, have_res = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key, extra;
    ls >> key;
    // OctoMap reads the header token by token: a line with more than its key and value would
    // make it start the node data elsewhere than here.
    const auto one_value = [&](bool ok) {
      if (!ok || ls >> extra)
        throw MapFileError(path, "bad OctoMap header: expected '" + key + "' and one valid value on a line of its own, got '" +
                                     line.substr(0, 40) + "'");
      return true;
    };
    if (key == "id") one_value(static_cast<bool>(ls >> h.id));
    else if (key == "size") have_size = one_value(static_cast<bool>(ls >> h.size));
    else if (key == "res") have_res = one_value(static_cast<bool>(ls >> h.res));
    else if (key == "data") {
      if (h.id.empty() || !have_size || !have_res || !(h.res > 0.0) || !std::isfinite(h.res))
        throw MapFileError(path, "bad OctoMap header: expected 'id', 'size' and a positive 'res' before 'data'");
      const std::streamoff at = in.tellg();
      h.data_offset = at < 0 ? data.size() : static_cast<std::size_t>(at);
      return h;
    } else if (!key.empty()) {
      throw MapFileError(path, "bad OctoMap header: unknown line '" + line.substr(0, 40) + "'");
    }
  }
  throw MapFileError(path, "bad OctoMap header: no 'data' line (truncated file?)");
}

/// Walks the node data as OctoMap's recursive readers will (`.ot`: per node a float and a byte of
/// child bits; `.bt`: per node two bytes of 2-bit child codes, 11 = a child with children), with a
/// stack of its own, and refuses data that would take them deeper than the tree's 16 levels (a
/// stack overflow in OctoMap), past the end of the file, or to another node count than the header's.
void check_node_data(const std::string& data, const Header& h, bool binary, const std::string& path) {
  constexpr int kLeafDepth = 16;  // octomap::OcTree's tree_depth
  const std::size_t node_bytes = binary ? 2 : 5;
  struct Open {
    int depth;
    unsigned inner;  ///< children whose own data is still to read, one bit each
  };
  std::vector<Open> open;
  std::size_t pos = h.data_offset, nodes = 1, read = 0;
  // Reads the node at `depth` whose data starts at `pos` and opens it.
  const auto read_node = [&](int depth) {
    if (data.size() - pos < node_bytes)
      throw MapFileError(path, "truncated or corrupt: the node data ends after " + std::to_string(read) + " of the " +
                                   std::to_string(h.size) + " nodes the header announces");
    const auto* b = reinterpret_cast<const unsigned char*>(data.data() + pos);
    pos += node_bytes;
    ++read;
    unsigned children = 0, inner = 0;
    if (binary) {
      const unsigned codes = b[0] | (b[1] << 8u);  // child i: bits 2i, 2i+1
      for (unsigned i = 0; i < 8; ++i) {
        const unsigned code = (codes >> (2 * i)) & 3u;
        if (code != 0) children |= 1u << i;
        if (code == 3) inner |= 1u << i;
      }
    } else {
      children = inner = b[4];
    }
    nodes += std::bitset<8>(children).count();
    if (children != 0 && depth >= kLeafDepth)
      throw MapFileError(path, "corrupt node data: a node at depth " + std::to_string(depth) + " has children (an OcTree has " +
                                   std::to_string(kLeafDepth) + " levels)");
    if (nodes > h.size)
      throw MapFileError(path, "corrupt node data: more nodes than the " + std::to_string(h.size) + " the header announces");
    open.push_back({depth, inner});
  };
  read_node(0);
  while (!open.empty()) {
    Open& top = open.back();
    if (top.inner == 0) {
      open.pop_back();
      continue;
    }
    top.inner &= top.inner - 1;  // OctoMap reads the children in order: the lowest bit first
    read_node(top.depth + 1);
  }
  if (nodes != h.size)
    throw MapFileError(path, "truncated or corrupt: the header announces " + std::to_string(h.size) + " nodes, the data holds " +
                                 std::to_string(nodes));
}

void apply_sensor_model(octomap::OcTree& tree, const SensorModel& m) {
  tree.setProbHit(m.prob_hit);
  tree.setProbMiss(m.prob_miss);
  tree.setClampingThresMin(m.clamp_min);
  tree.setClampingThresMax(m.clamp_max);
  tree.setOccupancyThres(m.occupancy_threshold);
}

/// Where the full-resolution voxel centres of a node (centre c, edge `size`) lie relative to b.
enum class Side { Inside, Outside, Straddles };
Side classify(const octomap::point3d& c, double size, double res, const Aabb& b) {
  bool all_in = true;
  for (int a = 0; a < 3; ++a) {
    const double lo = c(a) - 0.5 * size + 0.5 * res, hi = c(a) + 0.5 * size - 0.5 * res;
    if (hi < b.min[a] || lo > b.max[a]) return Side::Outside;
    if (lo < b.min[a] || hi > b.max[a]) all_in = false;
  }
  return all_in ? Side::Inside : Side::Straddles;
}

/// Turns an inner node into a leaf (so that deleting it frees everything): OctoMap's deleteNode
/// leaves the child array of an inner node allocated, and its node destructor then asserts.
/// `has_child_array`: the node is known to hold a child array even if every entry is empty (what
/// crop_node leaves), which nodeHasChildren() cannot tell.
void collapse(octomap::OcTree& tree, octomap::OcTreeNode* node, bool has_child_array = false) {
  if (!has_child_array && !tree.nodeHasChildren(node)) return;
  for (unsigned i = 0; i < 8; ++i) {
    octomap::OcTreeNode* child = tree.nodeChildExists(node, i) ? tree.getNodeChild(node, i) : tree.createNodeChild(node, i);
    collapse(tree, child);
    child->setLogOdds(0.0f);
  }
  tree.pruneNode(node);
}

/// Keeps the part of a node (centre c, edge `size`) that straddles b's boundary whose voxel
/// centres lie inside b: leaves are split, children wholly outside removed. Returns true when
/// nothing is left (every child it had lay outside); the caller then removes the node.
bool crop_node(octomap::OcTree& tree, octomap::OcTreeNode* node, const octomap::point3d& c, double size, double res,
               const Aabb& b) {
  if (!tree.nodeHasChildren(node)) tree.expandNode(node);
  const double q = 0.25 * size;
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const octomap::point3d cc(static_cast<float>(c.x() + ((i & 1) ? q : -q)), static_cast<float>(c.y() + ((i & 2) ? q : -q)),
                              static_cast<float>(c.z() + ((i & 4) ? q : -q)));
    octomap::OcTreeNode* child = tree.getNodeChild(node, i);
    const Side side = classify(cc, 0.5 * size, res, b);
    const bool emptied = side == Side::Straddles && crop_node(tree, child, cc, 0.5 * size, res, b);
    if (side == Side::Outside || emptied) {
      collapse(tree, child, emptied);
      tree.deleteNodeChild(node, i);
    }
  }
  return !tree.nodeHasChildren(node);
}

/// Removes every voxel whose full-resolution centre lies outside b (pruned leaves that straddle
/// the boundary are split first).
void crop(octomap::OcTree& tree, const Aabb& b) {
  if (b.empty() || tree.size() == 0) return;
  const double res = tree.getResolution();
  const double root_size = res * static_cast<double>(1u << tree.getTreeDepth());
  const octomap::point3d centre(0.0f, 0.0f, 0.0f);
  const Side side = classify(centre, root_size, res, b);
  if (side == Side::Outside) {
    tree.clear();
    return;
  }
  if (side == Side::Straddles && crop_node(tree, tree.getRoot(), centre, root_size, res, b)) {
    tree.clear();
    return;
  }
  tree.updateInnerOccupancy();
}

}  // namespace

void SensorModel::validate() const {
  auto in = [](double v, double lo, double hi, const char* name, const char* range) {
    if (!(v > lo && v < hi))
      throw std::invalid_argument(std::string("SensorModel.") + name + ": expected a number in " + range + ", got " +
                                  std::to_string(v));
  };
  in(prob_hit, 0.5, 1.0, "prob_hit", "(0.5, 1)");
  in(prob_miss, 0.0, 0.5, "prob_miss", "(0, 0.5)");
  in(clamp_min, 0.0, 1.0, "clamp_min", "(0, 1)");
  in(clamp_max, 0.0, 1.0, "clamp_max", "(0, 1)");
  in(occupancy_threshold, clamp_min, clamp_max, "occupancy_threshold", "(clamp_min, clamp_max)");
}

struct OccupancyMap::Impl {
  std::shared_ptr<octomap::OcTree> tree;
  std::uint64_t revision = 0;
  SensorModel sensor;
  Aabb bounds;

  mutable std::mutex edt_mutex;
  mutable std::unique_ptr<DynamicEDTOctomap> edt;
  mutable std::uint64_t edt_revision = ~std::uint64_t{0};
  mutable double edt_max = 0.0;
  mutable Aabb edt_bounds;
  mutable bool edt_unknown = false;

  explicit Impl(std::shared_ptr<octomap::OcTree> t) : tree(std::move(t)) {}
  Impl(const Impl& other)
      : tree(std::make_shared<octomap::OcTree>(*other.tree)), sensor(other.sensor), bounds(other.bounds) {
    apply_sensor_model(*tree, sensor);
  }
  void changed() { ++revision; }
  /// After an insertion: drop what lies outside the mapped volume.
  void inserted() {
    if (!bounds.empty()) crop(*tree, bounds);
    changed();
  }
};

OccupancyMap::OccupancyMap(double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw std::invalid_argument("OccupancyMap: resolution must be finite and > 0, got " + std::to_string(resolution_m));
  impl_ = std::make_unique<Impl>(std::make_shared<octomap::OcTree>(resolution_m));
  apply_sensor_model(*impl_->tree, impl_->sensor);
}
OccupancyMap::OccupancyMap(double resolution_m, const SensorModel& sensor) : OccupancyMap(resolution_m) {
  set_sensor_model(sensor);
}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(const OccupancyMap& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

double OccupancyMap::resolution() const { return impl_->tree->getResolution(); }
std::shared_ptr<const octomap::OcTree> OccupancyMap::octree() const { return impl_->tree; }

void OccupancyMap::set_sensor_model(const SensorModel& sensor) {
  sensor.validate();
  impl_->sensor = sensor;
  apply_sensor_model(*impl_->tree, sensor);
  impl_->changed();  // the occupancy threshold changes what counts as an obstacle
}
SensorModel OccupancyMap::sensor_model() const { return impl_->sensor; }

void OccupancyMap::set_bounds(const Aabb& bounds) {
  if (!bounds.empty() && !(bounds.min.allFinite() && bounds.max.allFinite()))
    throw std::invalid_argument("OccupancyMap::set_bounds: expected finite bounds (or empty ones for no limit)");
  impl_->bounds = bounds;
  impl_->inserted();
}
Aabb OccupancyMap::bounds() const { return impl_->bounds; }

void OccupancyMap::insert_ping(const Eigen::Vector3d& origin, const PointsRef& points, double max_range_m) {
  if (!origin.allFinite()) throw std::invalid_argument("insert_ping: origin must be finite");
  if (!points.allFinite()) throw std::invalid_argument("insert_ping: points must be finite");
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) throw std::invalid_argument("insert_ping: max_range must be finite and > 0");
  octomap::Pointcloud cloud;
  cloud.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    cloud.push_back(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)), static_cast<float>(points(i, 2)));
  impl_->tree->insertPointCloud(cloud, to_point(origin), max_range_m);
  impl_->inserted();
}

void OccupancyMap::insert_scan(const SonarScan& scan, bool dropouts_as_free, std::size_t threads,
                               const std::function<void()>& check) {
  check_scan(scan);
  const double max_range = insert_max_range(scan.max_range_m);
  threads = detail::resolve_threads(threads);
  try {
    insert_pings(scan, dropouts_as_free, threads, check, max_range);
  } catch (...) {
    // A stop request or a failure: the map keeps the pings inserted so far, cropped to its
    // volume (a second failure while cropping must not hide the first).
    try {
      impl_->inserted();
    } catch (...) {
    }
    throw;
  }
  impl_->inserted();
}

void OccupancyMap::insert_pings(const SonarScan& scan, bool dropouts_as_free, std::size_t threads,
                                const std::function<void()>& check, double max_range) {
  octomap::OcTree& tree = *impl_->tree;
  auto origin = [&](std::size_t p) { return to_point(scan.origins.row(static_cast<Eigen::Index>(p)).transpose()); };
  constexpr std::size_t kBatch = 8;  // pings per batch of the pipeline, and between two checks
  if (threads <= 1 || scan.pings < 2) {
    octomap::Pointcloud cloud;
    for (std::size_t p = 0; p < scan.pings; ++p) {
      if (check && p % kBatch == 0) check();
      ping_cloud(scan, p, resolution(), dropouts_as_free, cloud);
      tree.insertPointCloud(cloud, origin(p), max_range);
    }
    return;
  }
  // A two-stage pipeline: while this thread applies batch k's updates in ping order, the other
  // threads compute batch k + 1's key sets (ray tracing only reads the tree's geometry).
  std::vector<PingKeys> current(kBatch), next(kBatch);
  auto compute = [&](std::size_t first, std::vector<PingKeys>& out) {
    const std::size_t n = std::min(kBatch, scan.pings - first);
    detail::parallel_for(n, threads - 1, 1, [&](std::size_t b, std::size_t e) {
      octomap::Pointcloud cloud;
      octomap::KeyRay ray;
      for (std::size_t i = b; i < e; ++i) {
        ping_cloud(scan, first + i, resolution(), dropouts_as_free, cloud);
        ping_keys(tree, cloud, origin(first + i), max_range, ray, out[i]);
      }
    });
  };
  compute(0, current);
  for (std::size_t first = 0; first < scan.pings; first += kBatch) {
    if (check) check();
    std::exception_ptr error;
    std::vector<std::thread> worker;  // at most one; joined on every way out of this scope
    detail::JoinAll join(worker);
    if (first + kBatch < scan.pings) {
      worker.emplace_back([&] {
        try {
          compute(first + kBatch, next);
        } catch (...) {
          error = std::current_exception();
        }
      });
    }
    const std::size_t n = std::min(kBatch, scan.pings - first);
    for (std::size_t i = 0; i < n; ++i) apply_keys(tree, current[i]);
    if (!worker.empty()) worker.front().join();
    if (error) std::rethrow_exception(error);
    std::swap(current, next);
  }
}

void OccupancyMap::save(const std::string& path) const {
  const std::string ext = map_extension(path, "save");
  std::ostringstream out(std::ios::binary);
  bool ok;
  if (ext == ".bt") {
    // writeBinary() thresholds and prunes in place: do it on a copy, never on the live tree.
    octomap::OcTree copy(*impl_->tree);
    ok = copy.writeBinary(out);
  } else {
    ok = impl_->tree->write(out);
  }
  if (!ok) throw MapFileError(path, "OctoMap could not serialise the octree");
  try {
    write_file_atomically(path, out.str());
  } catch (const FileError& e) {
    throw MapFileError(path, e.reason());
  }
}

OccupancyMap OccupancyMap::load(const std::string& path) {
  const std::string ext = map_extension(path, "load");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MapFileError(path, "cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapFileError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MapFileError(path, std::string("cannot read: ") + std::strerror(errno));
  const bool binary = ext == ".bt";
  const Header h = read_header(data, path, binary);
  if (h.id != "OcTree") throw MapFileError(path, "holds an octree of type '" + h.id + "', expected 'OcTree'");
  // OctoMap's readers recurse on child bits read from the stream, without a depth limit and
  // without stopping at its end: they only get data that check_node_data walked to its end.
  if (h.size > 0) check_node_data(data, h, binary, path);
  std::istringstream s(data);
  std::shared_ptr<octomap::OcTree> tree;
  QuietCerr quiet;
  if (binary) {
    tree = std::make_shared<octomap::OcTree>(h.res);
    if (!tree->readBinary(s)) throw MapFileError(path, "not a readable OctoMap binary tree (truncated or corrupt data)");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(s));
    auto* t = dynamic_cast<octomap::OcTree*>(abstract.get());
    if (!t) throw MapFileError(path, "not a readable OctoMap OcTree (.ot) file");
    abstract.release();
    tree.reset(t);
  }
  if (tree->size() != h.size)
    throw MapFileError(path, "truncated or corrupt: the header announces " + std::to_string(h.size) + " nodes, read " +
                                 std::to_string(tree->size()));
  // A NaN log-odds is neither free nor occupied to every later check (and FCL skips what lies
  // below such an inner node): refuse it, and infinite ones, naming the first voxel.
  for (auto it = tree->begin_tree(), end = tree->end_tree(); it != end; ++it) {
    const float v = it->getLogOdds();
    if (std::isfinite(v)) continue;
    const octomap::point3d c = it.getCoordinate();
    std::ostringstream where;
    where << "corrupt: the node at (" << c.x() << ", " << c.y() << ", " << c.z() << ") (edge " << it.getSize()
          << " m) has the log-odds " << v << ", expected a finite number";
    throw MapFileError(path, where.str());
  }
  OccupancyMap map(h.res);
  map.impl_ = std::make_unique<Impl>(std::move(tree));
  return map;
}

std::vector<double> OccupancyMap::probability(const PointsRef& points) const {
  std::vector<double> out(static_cast<std::size_t>(points.rows()), kNaN);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) continue;
    const octomap::OcTreeNode* n = impl_->tree->search(points(i, 0), points(i, 1), points(i, 2));
    if (n) out[static_cast<std::size_t>(i)] = n->getOccupancy();
  }
  return out;
}

std::vector<VoxelState> OccupancyMap::state(const PointsRef& points) const {
  std::vector<VoxelState> out(static_cast<std::size_t>(points.rows()), VoxelState::Unknown);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) continue;
    const octomap::OcTreeNode* n = impl_->tree->search(points(i, 0), points(i, 1), points(i, 2));
    if (n) out[static_cast<std::size_t>(i)] = impl_->tree->isNodeOccupied(n) ? VoxelState::Occupied : VoxelState::Free;
  }
  return out;
}

std::vector<double> OccupancyMap::clearance(const PointsRef& points, const ClearanceOptions& options) const {
  if (!(options.max_distance_m > 0.0) || !std::isfinite(options.max_distance_m))
    throw std::invalid_argument("clearance: max_distance must be finite and > 0");
  Aabb bounds = options.bounds;
  if (bounds.empty()) bounds = known_bounds();
  std::vector<double> out(static_cast<std::size_t>(points.rows()), kNaN);
  if (bounds.empty()) return out;
  if (!bounds.min.allFinite() || !bounds.max.allFinite()) throw std::invalid_argument("clearance: bounds must be finite");
  const double res = resolution();
  const Eigen::Vector3d cells = ((bounds.max - bounds.min) / res).array() + 1.0;
  const double volume = cells.prod();
  if (volume > 4e8)
    throw std::invalid_argument("clearance: the bounds span " + std::to_string(static_cast<long long>(volume)) +
                                " voxels (limit 4e8); give smaller bounds");
  std::lock_guard<std::mutex> lock(impl_->edt_mutex);
  if (!impl_->edt || impl_->edt_revision != impl_->revision || impl_->edt_max != options.max_distance_m ||
      impl_->edt_unknown != options.unknown_as_occupied || impl_->edt_bounds.min != bounds.min ||
      impl_->edt_bounds.max != bounds.max) {
    impl_->edt.reset();
    impl_->edt = std::make_unique<DynamicEDTOctomap>(static_cast<float>(options.max_distance_m), impl_->tree.get(),
                                                     to_point(bounds.min), to_point(bounds.max), options.unknown_as_occupied);
    impl_->edt->update();
    // The transform is rebuilt from scratch after any change, so the tree need not track them.
    impl_->tree->enableChangeDetection(false);
    impl_->tree->resetChangeDetection();
    impl_->edt_revision = impl_->revision;
    impl_->edt_max = options.max_distance_m;
    impl_->edt_bounds = bounds;
    impl_->edt_unknown = options.unknown_as_occupied;
  }
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d p = points.row(i).transpose();
    if (!p.allFinite() || (p.array() < bounds.min.array()).any() || (p.array() > bounds.max.array()).any()) continue;
    const float d = impl_->edt->getDistance(to_point(p));
    if (d == DynamicEDTOctomap::distanceValue_Error) continue;
    out[static_cast<std::size_t>(i)] = std::min(static_cast<double>(d), options.max_distance_m);
  }
  return out;
}

namespace {
VoxelSet export_voxels(const octomap::OcTree& tree, bool occupied) {
  VoxelSet v;
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it) == occupied) ++n;
  v.centers.resize(static_cast<Eigen::Index>(n), 3);
  v.probabilities.reserve(n);
  v.sizes.reserve(n);
  Eigen::Index i = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it) != occupied) continue;
    const octomap::point3d c = it.getCoordinate();
    v.centers.row(i++) << c.x(), c.y(), c.z();
    v.probabilities.push_back(it->getOccupancy());
    v.sizes.push_back(it.getSize());
  }
  return v;
}

std::size_t count_leaves(const octomap::OcTree& tree, bool occupied) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it) == occupied) ++n;
  return n;
}
}  // namespace

VoxelSet OccupancyMap::occupied_voxels() const { return export_voxels(*impl_->tree, true); }
VoxelSet OccupancyMap::free_voxels() const { return export_voxels(*impl_->tree, false); }
std::size_t OccupancyMap::num_occupied() const { return count_leaves(*impl_->tree, true); }
std::size_t OccupancyMap::num_free() const { return count_leaves(*impl_->tree, false); }

Aabb OccupancyMap::known_bounds() const {
  Aabb b;
  const auto& tree = *impl_->tree;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const double h = 0.5 * it.getSize();
    b.extend(Eigen::Vector3d(c.x() - h, c.y() - h, c.z() - h));
    b.extend(Eigen::Vector3d(c.x() + h, c.y() + h, c.z() + h));
  }
  return b;
}

MapQuality map_quality(const OccupancyMap& map, const Scene& scene, const SonarScan& scan, std::size_t threads) {
  const octomap::OcTree& tree = *map.octree();
  const double res = tree.getResolution();
  const unsigned depth = tree.getTreeDepth();
  MapQuality q;

  // Precision over full-resolution occupied voxels (pruned leaves expanded).
  std::vector<Eigen::Vector3d> centres;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d cc(c.x(), c.y(), c.z());
    if (it.getDepth() == depth) {
      centres.push_back(cc);
      continue;
    }
    const int n = 1 << (depth - it.getDepth());
    const Eigen::Vector3d first = cc.array() - 0.5 * it.getSize() + 0.5 * res;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) centres.push_back(first + res * Eigen::Vector3d(i, j, k));
  }
  q.occupied_voxels = centres.size();
  if (centres.empty()) {
    q.precision = kNaN;
  } else {
    Points pts(static_cast<Eigen::Index>(centres.size()), 3);
    for (std::size_t i = 0; i < centres.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = centres[i].transpose();
    const auto dist = scene.distance_batch(pts, threads);
    const auto near = std::count_if(dist.begin(), dist.end(), [&](double d) { return d <= res * (1.0 + 1e-9); });
    q.precision = static_cast<double>(near) / static_cast<double>(centres.size());
  }

  // Recall over the voxels holding the survey's noise-free returns.
  octomap::KeySet visible;
  for (Eigen::Index i = 0; i < scan.true_points.rows(); ++i) {
    if (!scan.true_points.row(i).allFinite()) continue;
    octomap::OcTreeKey key;
    if (tree.coordToKeyChecked(scan.true_points(i, 0), scan.true_points(i, 1), scan.true_points(i, 2), key)) visible.insert(key);
  }
  q.visible_voxels = visible.size();
  if (visible.empty()) {
    q.recall = kNaN;
    return q;
  }
  std::size_t covered = 0;
  for (const auto& key : visible) {
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          const int x = key[0] + dx, y = key[1] + dy, z = key[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) continue;
          const octomap::OcTreeNode* n = tree.search(octomap::OcTreeKey(static_cast<octomap::key_type>(x),
                                                                        static_cast<octomap::key_type>(y),
                                                                        static_cast<octomap::key_type>(z)));
          found = n && tree.isNodeOccupied(n);
        }
    if (found) ++covered;
  }
  q.recall = static_cast<double>(covered) / static_cast<double>(visible.size());
  return q;
}

double octomap_insert_baseline_s(const SonarScan& scan, double resolution_m, bool dropouts_as_free, OccupancyMap* result) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("octomap_insert_baseline_s: resolution must be > 0");
  check_scan(scan);
  std::vector<octomap::Pointcloud> clouds(scan.pings);
  for (std::size_t p = 0; p < scan.pings; ++p) ping_cloud(scan, p, resolution_m, dropouts_as_free, clouds[p]);
  std::vector<octomap::point3d> origins(scan.pings);
  for (std::size_t p = 0; p < scan.pings; ++p) origins[p] = to_point(scan.origins.row(static_cast<Eigen::Index>(p)).transpose());
  const double max_range = insert_max_range(scan.max_range_m);
  octomap::OcTree tree(resolution_m);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t p = 0; p < scan.pings; ++p) tree.insertPointCloud(clouds[p], origins[p], max_range);
  const auto t1 = std::chrono::steady_clock::now();
  if (result) {
    OccupancyMap out(resolution_m);
    out.impl_->tree = std::make_shared<octomap::OcTree>(tree);
    *result = std::move(out);
  }
  return std::chrono::duration<double>(t1 - t0).count();
}

}  // namespace riskplan::mapping
