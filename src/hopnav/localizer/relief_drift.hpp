#pragma once

namespace hopnav {

// Without map.dem the flow's steps are scaled by the barometer's height above
// the take-off ground, which is off by the relief's share of the height
// wherever the ground lies above or below the take-off ground (15 m of
// relief under a 40 m flight: a third). The flow drift fraction, sized for
// an AHRS's heading and a barometer's metre, holds none of it, so over hills
// a track the flow carried was 25-110 m off with a sigma of 6-16 m
// (docs/uncertainty.md). Each height the localiser finds from the frames (a
// failed local search's height search, a first fix's height trials) says
// how far the frames' scale had been off on this ground; their RMS, times
// the distance from the last fix, is what the relief adds to the drift from
// then on (the ground's error stays with the ground, so a strip flown out and
// back over it comes back). No height found, no term: on flat ground, or with
// a DEM, nothing changes.
class ReliefDrift {
 public:
  // A height found: the frames had been rectified at `height_m` above the
  // ground and the search found them `rise_m` lower (negative: higher).
  void add(double rise_m, double height_m);
  // The frames' scale measured off by `share` (the flow against the fixes:
  // flow_scale.hpp) with a measurement noise of `noise_variance` (of the
  // share), which is taken off its square so that noise alone adds nothing
  // on average.
  void add_share(double share, double noise_variance);
  // The relief's drift, a share of the distance from the fix (RMS of rise
  // over height, less the measurements' noise); 0 until a height is found.
  double fraction() const;
  int found() const { return found_; }

 private:
  double sum_squared_ = 0.0;
  int found_ = 0;
};

}  // namespace hopnav
