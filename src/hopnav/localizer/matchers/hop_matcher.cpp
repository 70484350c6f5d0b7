// HOP's own local search: the HOG particle search, coarse to fine.
#include "hopnav/localizer/matcher.hpp"

namespace hopnav {
namespace {

class HopMatcher final : public Matcher {
 public:
  explicit HopMatcher(Registrar& registrar) : registrar_(registrar) {}

  LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) override {
    const cv::Mat& rectified = frame.image;
    const Registration r = registrar_.locate_near(rectified, predicted);
    LocalMatch m;
    m.fixed = r.fixed;
    if (!m.fixed) m.refused = Reason::registration_match_weak;  // MD above tau_d
    m.centre = r.centre;
    m.level = r.level;
    m.md = r.md;
    m.psr = r.psr;
    m.evaluated = r.evaluated;
    return m;
  }
  bool on_global_md_scale() const override { return true; }

 private:
  Registrar& registrar_;
};

}  // namespace

std::unique_ptr<Matcher> make_hop_matcher(Registrar& registrar) { return std::make_unique<HopMatcher>(registrar); }

}  // namespace hopnav
