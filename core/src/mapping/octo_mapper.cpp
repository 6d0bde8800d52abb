#include "acslam/mapping/octo_mapper.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <octomap/OcTree.h>

namespace acslam {

OctoMapper::OctoMapper(const OctoMapperParams& params)
    : params_(params), tree_(std::make_unique<octomap::OcTree>(params.resolution)) {
  tree_->enableChangeDetection(true);
}

OctoMapper::~OctoMapper() = default;

void OctoMapper::insert(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin, bool lazy) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite()) cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  if (cloud.size() == 0) return;
  for (const auto& p : cloud) max_z_ = std::max(max_z_, static_cast<double>(p.z()));
  max_z_ = std::max(max_z_, origin.z());
  tree_->insertPointCloud(cloud, octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                                  static_cast<float>(origin.z())),
                          params_.max_range, lazy, /*discretize=*/true);
}

void OctoMapper::finishBatch() { tree_->updateInnerOccupancy(); }

int8_t OctoMapper::columnValue(double x, double y, double z_top) const {
  bool free = false;
  const double res = params_.resolution;
  // voxel centres inside the band
  const double z0 = (std::floor(params_.z_min / res) + 0.5) * res;
  for (double z = z0 < params_.z_min ? z0 + res : z0; z <= z_top; z += res) {
    const octomap::OcTreeNode* n = tree_->search(x, y, z);
    if (!n) continue;
    if (tree_->isNodeOccupied(n)) return GridMap::kOccupied;
    free = true;
  }
  return free ? GridMap::kFree : GridMap::kUnknown;
}

void OctoMapper::ensureCovers(double x, double y) {
  const double res = params_.resolution;
  if (!grid_.empty()) {
    Cell c;
    if (grid_.worldToCell({x, y}, &c)) return;
  }
  // New bounds aligned to the voxel grid (cell centres = voxel centres).
  double x0 = x - params_.grow_margin, y0 = y - params_.grow_margin;
  double x1 = x + params_.grow_margin, y1 = y + params_.grow_margin;
  if (!grid_.empty()) {
    x0 = std::min(x0, grid_.origin().x);
    y0 = std::min(y0, grid_.origin().y);
    x1 = std::max(x1, grid_.origin().x + grid_.width() * res);
    y1 = std::max(y1, grid_.origin().y + grid_.height() * res);
  }
  x0 = std::floor(x0 / res) * res;
  y0 = std::floor(y0 / res) * res;
  const int w = static_cast<int>(std::ceil((x1 - x0) / res)), h = static_cast<int>(std::ceil((y1 - y0) / res));
  GridMap g(w, h, res, {x0, y0, 0.0}, GridMap::kUnknown);
  if (!grid_.empty()) {
    const int dx = static_cast<int>(std::lround((grid_.origin().x - x0) / res));
    const int dy = static_cast<int>(std::lround((grid_.origin().y - y0) / res));
    for (int yy = 0; yy < grid_.height(); ++yy)
      for (int xx = 0; xx < grid_.width(); ++xx) g.set(xx + dx, yy + dy, grid_.at(xx, yy));
  }
  grid_ = std::move(g);
}

std::size_t OctoMapper::updateGrid() {
  // Unique changed columns.
  std::set<std::pair<octomap::key_type, octomap::key_type>> columns;
  for (auto it = tree_->changedKeysBegin(); it != tree_->changedKeysEnd(); ++it) columns.insert({it->first[0], it->first[1]});
  tree_->resetChangeDetection();
  if (columns.empty()) return 0;
  // nothing is mapped above the highest point or sensor inserted (getMetricMax would traverse
  // the whole tree)
  const double z_top = std::min(params_.z_max, max_z_ + params_.resolution);
  for (const auto& [kx, ky] : columns) {
    const double x = tree_->keyToCoord(kx), y = tree_->keyToCoord(ky);
    ensureCovers(x, y);
    Cell c;
    if (!grid_.worldToCell({x, y}, &c)) continue;
    grid_.set(c, columnValue(x, y, z_top));
  }
  return columns.size();
}

std::size_t OctoMapper::leafCount() const { return tree_->getNumLeafNodes(); }

void OctoMapper::clear() {
  max_z_ = -1e300;
  tree_->clear();
  tree_->resetChangeDetection();
  grid_ = GridMap();
}

}  // namespace acslam
