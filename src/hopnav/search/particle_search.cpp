#include "hopnav/search/particle_search.hpp"

#include <algorithm>
#include <cmath>

#include "hopnav/core/error.hpp"
#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/search/parabola.hpp"

namespace hopnav {

std::string to_string(SearchLevel level) {
  switch (level) {
    case SearchLevel::coarse: return "coarse";
    case SearchLevel::fine: return "fine";
    case SearchLevel::global: return "global";
    case SearchLevel::none: return "none";
  }
  return "none";
}

ParticleSearch::ParticleSearch(HogTileCache& table, ParticleSearchOptions options)
    : table_(table), options_(std::move(options)), rng_(options_.seed) {}

std::vector<cv::Point> ParticleSearch::grid_nodes(cv::Point centre, int side, int step) const {
  const int half_steps = (side / 2) / step;  // nodes within side/2 of the centre
  std::vector<cv::Point> nodes;
  for (int i = -half_steps; i <= half_steps; ++i) {
    for (int j = -half_steps; j <= half_steps; ++j) {
      const cv::Point p(centre.x + j * step, centre.y + i * step);
      if (table_.contains_window(p.x, p.y)) nodes.push_back(p);
    }
  }
  return nodes;
}

std::vector<Particle> ParticleSearch::evaluate(const std::vector<cv::Point>& nodes,
                                               const FrameDescriptor& frame) {
  std::vector<Particle> out;
  out.reserve(nodes.size());
  for (const auto& p : nodes) out.push_back({p, table_.distance_at(p.x, p.y, frame)});
  return out;
}

// Bounds the 1-px descent of the sub-pixel refinement (moves per grid step).
constexpr int kDescentMovesPerStep = 4;

cv::Point2d ParticleSearch::refine_subpixel(cv::Point best, int step,
                                            const FrameDescriptor& frame, double* md,
                                            int* evaluated) {
  // 1. Descend on the 1-px grid from the winning node to a local minimum of
  //    d: the true place can be up to a grid diagonal away from the node, and
  //    with coarse HOG cells a node beside it can win.
  const int max_moves = kDescentMovesPerStep * std::max(step, 1);
  cv::Point at = best;
  double best_d = table_.distance_at(best.x, best.y, frame);
  for (int move = 0; move < max_moves; ++move) {
    cv::Point next = at;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point p(at.x + dx, at.y + dy);
        if ((dx == 0 && dy == 0) || !table_.contains_window(p.x, p.y)) continue;
        const double d = table_.distance_at(p.x, p.y, frame);
        ++*evaluated;
        if (d < best_d) best_d = d, next = p;
      }
    }
    if (next == at) break;
    at = next;
  }
  *md = best_d;
  // 2. Sub-pixel vertex along each axis where both neighbours exist.
  auto d_at = [&](int x, int y) { return table_.distance_at(x, y, frame); };
  cv::Point2d out(at.x, at.y);
  if (table_.contains_window(at.x - 1, at.y) && table_.contains_window(at.x + 1, at.y)) {
    out.x += parabola_vertex_offset(d_at(at.x - 1, at.y), best_d, d_at(at.x + 1, at.y));
  }
  if (table_.contains_window(at.x, at.y - 1) && table_.contains_window(at.x, at.y + 1)) {
    out.y += parabola_vertex_offset(d_at(at.x, at.y - 1), best_d, d_at(at.x, at.y + 1));
  }
  return out;
}

SearchResult ParticleSearch::search(const FrameDescriptor& frame,
                                    cv::Point2d predicted_top_left) {
  if (!std::isfinite(predicted_top_left.x) || !std::isfinite(predicted_top_left.y)) {
    throw Error("search: the predicted position is not finite");
  }
  if (frame.values.size() != static_cast<size_t>(table_.options().descriptor_size())) {
    throw Error("search: frame descriptor does not match the map's HOG layout");
  }
  const cv::Point centre(static_cast<int>(std::lround(predicted_top_left.x)),
                         static_cast<int>(std::lround(predicted_top_left.y)));
  table_.prefetch_near(centre.x, centre.y);  // the tiles the next frames will want
  SearchResult result;
  result.top_left = predicted_top_left;

  auto decide = [&](SearchLevel level, const std::vector<Particle>& particles, int step) {
    const SearchScores s = score_particles(particles, options_.sigma, options_.psr_exclusion_px);
    result.level = level;
    result.md = s.md;
    result.psr = s.psr;
    result.evaluated += static_cast<int>(particles.size());
    if (options_.refine == "subpixel") {
      result.best_top_left = refine_subpixel(particles[s.best].position, step, frame, &result.md,
                                             &result.evaluated);
    } else {
      result.best_top_left = s.weighted_mean;
    }
    if (result.md > options_.distance_threshold) return false;
    result.accepted = true;
    result.top_left = result.best_top_left;
    return true;
  };

  // Coarse: N distinct nodes drawn at random from the Delta_c grid.
  std::vector<cv::Point> nodes = grid_nodes(centre, options_.coarse_side, options_.coarse_step);
  if (!nodes.empty()) {
    const size_t n = std::min(nodes.size(), static_cast<size_t>(options_.particles));
    for (size_t i = 0; i < n; ++i) {  // partial Fisher-Yates: the first n are the draw
      std::uniform_int_distribution<size_t> pick(i, nodes.size() - 1);
      std::swap(nodes[i], nodes[pick(rng_)]);
    }
    nodes.resize(n);
    const std::vector<Particle> coarse = evaluate(nodes, frame);
    const bool ok = decide(SearchLevel::coarse, coarse, options_.coarse_step);
    result.coarse_md = score_particles(coarse, options_.sigma, options_.psr_exclusion_px).md;
    if (ok) return result;
  }
  // Fine: the whole Delta_f grid of the s_f square, again around the prediction.
  nodes = grid_nodes(centre, options_.fine_side, options_.fine_step);
  if (!nodes.empty()) {
    const std::vector<Particle> fine = evaluate(nodes, frame);
    result.fine_md = score_particles(fine, options_.sigma, options_.psr_exclusion_px).md;
    if (decide(SearchLevel::fine, fine, options_.fine_step)) return result;
  }
  result.top_left = predicted_top_left;  // outlier: the prediction stands
  return result;
}

}  // namespace hopnav
