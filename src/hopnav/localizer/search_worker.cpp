#include "hopnav/localizer/search_worker.hpp"

namespace hopnav {

template class BackgroundWorker<GlobalSearcher>;

}  // namespace hopnav
