// cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE) for the
// cameras' 8-bit intensity images, bit for bit and without OpenCV's per-call costs: the blur of
// the simulated optics (CameraSpec::blur_sigma) was 2 % of an experiment (README, Exploration
// speed). See gaussian_blur.cpp for how OpenCV's fixed-point result is reproduced and which
// inputs are handed to OpenCV itself.
#pragma once

#include <opencv2/core.hpp>

namespace acslam {
namespace sim {

// Gaussian blur of a CV_8UC1 image, identical to cv::GaussianBlur(src, dst, Size(0, 0), sigma,
// sigma, BORDER_REPLICATE). dst is (re)allocated as CV_8UC1 of src's size; src is only read
// (dst == src works, as in OpenCV). Computed here: CV_8UC1, not a submatrix, width and height
// >= 2, kernel size <= 31 (0 < sigma < about 5.08); anything else goes to cv::GaussianBlur with
// the same arguments. Thread-safe (the kernel cache is per thread).
void gaussianBlurExact(const cv::Mat& src, cv::Mat& dst, double sigma);

}  // namespace sim
}  // namespace acslam
