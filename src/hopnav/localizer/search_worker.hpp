#pragma once
#include "hopnav/localizer/background_worker.hpp"
#include "hopnav/localizer/global_searcher.hpp"

namespace hopnav {

// The global searches (first fix, re-initialisation) beside the tracking:
// localizer.search_worker's schedule (apply_after_s of sensor time later).
using SearchWorker = BackgroundWorker<GlobalSearcher>;
extern template class BackgroundWorker<GlobalSearcher>;

}  // namespace hopnav
