#include "hopnav/search/ncc_search.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/search/parabola.hpp"

namespace hopnav {

NccResult ncc_search(const cv::Mat& map_grey, const cv::Mat& window, cv::Point2d predicted, int search_side,
                     double min_score) {
  NccResult r;
  r.top_left = predicted;
  const int half = search_side / 2;
  const cv::Rect wanted(static_cast<int>(std::lround(predicted.x)) - half,
                        static_cast<int>(std::lround(predicted.y)) - half, window.cols + 2 * half,
                        window.rows + 2 * half);
  const cv::Rect area = wanted & cv::Rect(0, 0, map_grey.cols, map_grey.rows);
  if (area.width < window.cols || area.height < window.rows) return r;
  cv::Mat scores;
  cv::matchTemplate(map_grey(area), window, scores, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(scores, nullptr, &best, nullptr, &at);
  r.score = best;
  cv::Point2d p(at);
  auto v = [&](int x, int y) { return static_cast<double>(scores.at<float>(y, x)); };
  if (at.x > 0 && at.x + 1 < scores.cols) p.x += parabola_vertex_offset(v(at.x - 1, at.y), best, v(at.x + 1, at.y));
  if (at.y > 0 && at.y + 1 < scores.rows) p.y += parabola_vertex_offset(v(at.x, at.y - 1), best, v(at.x, at.y + 1));
  // The best place even when rejected, for diagnostics and benchmarks.
  r.top_left = p + cv::Point2d(area.tl());
  r.accepted = best >= min_score;
  return r;
}

}  // namespace hopnav
