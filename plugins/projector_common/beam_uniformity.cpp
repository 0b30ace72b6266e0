#include "beam_uniformity.hpp"

#include <algorithm>
#include <stdexcept>

namespace lvo::image {

namespace {

// Columns with at least one non-zero pixel; others are outside the azimuth window.
std::vector<int> columns_with_data(const cv::Mat& image) {
  std::vector<int> cols;
  for (int c = 0; c < image.cols; ++c) {
    for (int r = 0; r < image.rows; ++r) {
      if (image.at<float>(r, c) != 0.0f) {
        cols.push_back(c);
        break;
      }
    }
  }
  return cols;
}

double median_row_step(const cv::Mat& image, int row, const std::vector<int>& cols, std::vector<float>& scratch) {
  scratch.clear();
  for (int c : cols) scratch.push_back(image.at<float>(row, c) - image.at<float>(row - 1, c));
  auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), mid, scratch.end());
  return *mid;
}

// Remove a + b * i fitted by least squares over i = 0..n-1.
void remove_linear_trend(std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  if (y.size() < 2) return;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < y.size(); ++i) {
    const double x = static_cast<double>(i);
    sx += x;
    sy += y[i];
    sxx += x * x;
    sxy += x * y[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double a = (sy - b * sx) / n;
  for (size_t i = 0; i < y.size(); ++i) y[i] -= a + b * static_cast<double>(i);
}

}  // namespace

std::vector<double> compute_dark_count(const cv::Mat& image) {
  CV_Assert(image.type() == CV_32FC1);
  std::vector<double> dc(static_cast<size_t>(image.rows), 0.0);
  const std::vector<int> cols = columns_with_data(image);
  if (cols.empty() || image.rows < 2) return dc;
  std::vector<float> scratch;
  scratch.reserve(cols.size());
  for (int i = 1; i < image.rows; ++i)
    dc[static_cast<size_t>(i)] = dc[static_cast<size_t>(i) - 1] + median_row_step(image, i, cols, scratch);
  remove_linear_trend(dc);
  const double lowest = *std::min_element(dc.begin(), dc.end());
  for (double& d : dc) d -= lowest;
  return dc;
}

BeamUniformityCorrector::BeamUniformityCorrector(const BeamUniformityConfig& config) : config_(config) {
  if (config_.damping < 0 || config_.damping >= 1 || config_.update_every < 1)
    throw std::invalid_argument("beam uniformity: damping must be in [0, 1) and update_every >= 1");
}

void BeamUniformityCorrector::reset() {
  dark_count_.clear();
  counter_ = 0;
}

void BeamUniformityCorrector::apply(cv::Mat& image, bool update_state) {
  CV_Assert(image.type() == CV_32FC1);
  if (image.empty()) return;
  if (dark_count_.size() != static_cast<size_t>(image.rows)) {
    dark_count_ = compute_dark_count(image);
    counter_ = 0;
  } else if (update_state && counter_ == 0) {
    const std::vector<double> fresh = compute_dark_count(image);
    for (size_t i = 0; i < fresh.size(); ++i)
      dark_count_[i] = config_.damping * dark_count_[i] + (1.0 - config_.damping) * fresh[i];
  }
  if (update_state) counter_ = (counter_ + 1) % config_.update_every;
  for (int r = 0; r < image.rows; ++r) {
    cv::Mat row = image.row(r);
    row -= dark_count_[static_cast<size_t>(r)];
    cv::max(row, 0.0, row);
  }
}

}  // namespace lvo::image
