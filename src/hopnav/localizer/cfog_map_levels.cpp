#include "hopnav/localizer/cfog_map_levels.hpp"

#include <string>

#include "hopnav/core/error.hpp"
#include "hopnav/core/units.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/search/map_pyramid.hpp"

namespace hopnav {

CfogMapLevels::CfogMapLevels(const Map& map, const CfogOptions& options, const std::vector<int>& halvings,
                             bool with_cubes) {
  std::vector<int> wanted = halvings;
  wanted.push_back(0);
  for (int h : wanted) {
    if (h < 0) throw Error("cfog map levels: a level cannot be finer than the map");
    if (levels_.count(h) != 0) continue;
    const PyramidLevel images = stored_or_halved(map.grey(), map.valid(), map.levels(), h);
    Level level;
    level.grey = images.grey;
    level.valid = images.valid;
    if (with_cubes && options.map_cache_mb > 0.0) {
      level.cubes = std::make_unique<CfogMapCache>(level.grey, level.valid, options,
                                                   static_cast<std::size_t>(options.map_cache_mb * kBytesPerMib));
    }
    levels_.emplace(h, std::move(level));
  }
}

std::shared_ptr<CfogMapLevels> CfogMapLevels::for_layouts(const Map& map, const CfogOptions& options,
                                                          const std::vector<HogOptions>& layouts) {
  std::vector<int> halvings;
  for (const HogOptions& hog : layouts) halvings.push_back(cfog_halvings(hog.window, map.px_per_m(), options));
  return std::make_shared<CfogMapLevels>(map, options, halvings, true);
}

std::shared_ptr<CfogMapLevels> CfogMapLevels::without_cubes() const {
  std::shared_ptr<CfogMapLevels> out(new CfogMapLevels());  // the constructor is private
  for (const auto& [h, level] : levels_) {
    Level images;
    images.grey = level.grey;  // cv::Mat shares its pixels
    images.valid = level.valid;
    out->levels_.emplace(h, std::move(images));
  }
  return out;
}

const CfogMapLevels::Level& CfogMapLevels::level(int halvings) const {
  const auto it = levels_.find(halvings);
  if (it == levels_.end()) throw Error("cfog map levels: no level of " + std::to_string(halvings) + " halvings");
  return it->second;
}

void CfogMapLevels::start_maker(int nice) {
  for (auto& [h, level] : levels_) {
    if (level.cubes) level.cubes->start_maker(nice);
  }
}

void CfogMapLevels::stop_maker() {
  for (auto& [h, level] : levels_) {
    if (level.cubes) level.cubes->stop_maker();
  }
}

void CfogMapLevels::start_frame() {
  for (auto& [h, level] : levels_) {
    if (level.cubes) level.cubes->start_frame();
  }
}

void CfogMapLevels::prefetch(cv::Rect area) {
  for (auto& [h, level] : levels_) {
    if (!level.cubes) continue;
    // The level's pixel i covers the map's pixels from (i << h) on.
    const int scale = 1 << h;
    const cv::Point tl(area.x / scale, area.y / scale);
    const cv::Point br((area.x + area.width + scale - 1) / scale, (area.y + area.height + scale - 1) / scale);
    level.cubes->prefetch(cv::Rect(tl, br));
  }
}

}  // namespace hopnav
