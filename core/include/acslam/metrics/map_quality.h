// Map quality of an occupancy grid against a ground-truth grid, on occupancy images as the
// paper compares them (MSE, SSIM, NCC, cosine similarity).
//
// Alignment: the map is sampled at every ground-truth cell centre, through the known pose of
// the map's frame in the truth frame (no registration). Cropping: the bounding box of the
// truth's free cells, grown by `margin`. Images: occupied (>= 65) -> 0, free (0..64) -> 1,
// unknown -> 0.5 (the map_server gray, scaled), for both maps; every cell of the crop counts,
// so unexplored space lowers the scores.
#pragma once

#include "acslam/grid_map.h"

namespace acslam {

struct MapQuality {
  double mse = 0;     // mean squared difference of the images in [0, 1]
  double ssim = 0;    // mean SSIM, Gaussian window 11 x 11, sigma 1.5, C1 = 0.01^2, C2 = 0.03^2
  double ncc = 0;     // normalised cross-correlation (Pearson) in [-1, 1]
  double cs = 0;      // cosine similarity in [0, 1]
  int width = 0, height = 0;  // size of the compared crop, cells
};

MapQuality compareMaps(const GridMap& map, const GridMap& truth, const Pose2D& map_in_truth = {},
                       double margin = 0.5);

}  // namespace acslam
