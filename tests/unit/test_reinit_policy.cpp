#include <gtest/gtest.h>

#include "hopnav/localizer/reinit_policy.hpp"

namespace {

using hopnav::judge_reinit;
using hopnav::ReinitCandidate;
using hopnav::ReinitPolicy;
using hopnav::ReinitVerdict;

// Figures of the 250 Mpx mosaic flight (two-date patch, frame 843): the
// track's own place scored MD 0.508 this frame (rejected only as an MD rise),
// the global peak 718 m away (2,258 px at 3.15 px/m) 0.696.
ReinitCandidate wrong_far_peak() {
  ReinitCandidate c;
  c.distance_px = 2258.0;
  c.reach_px = 20.0;
  c.md = 0.696;
  c.track_md_known = true;
  c.track_md = 0.508;
  c.can_fall_back = true;
  return c;
}

TEST(ReinitPolicy, AFarPeakThatMatchesWorseThanTheTrackIsRefused) {
  EXPECT_EQ(judge_reinit(wrong_far_peak(), ReinitPolicy{}), ReinitVerdict::refused);
}

TEST(ReinitPolicy, AFarPeakMustMatchClearlyBetterThanTheTrack) {
  // Frame 847 of the same flight: a wrong peak 1.3 km off scored 0.541, the
  // track's place 0.705 (HOG itself preferred the wrong place, by 0.164).
  ReinitCandidate c = wrong_far_peak();
  c.distance_px = 4052.0;
  c.md = 0.541;
  c.track_md = 0.705;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::refused);
  // With no margin, better is enough.
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{true, 0.0}), ReinitVerdict::tentative);
  c.md = c.track_md + 0.001;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{true, 0.0}), ReinitVerdict::refused) << "worse keeps the track";
  c.md = c.track_md - 0.25;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::tentative) << "beyond the margin";
}

TEST(ReinitPolicy, AFarPeakThatMatchesBetterIsTentative) {
  // The demo's 500 m kidnapping: the right place 56 px away scored 0.282,
  // the track's place 0.722.
  ReinitCandidate c = wrong_far_peak();
  c.distance_px = 56.0;
  c.track_md = 0.722;
  c.md = 0.282;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, ANearFixIsNotHeldToTheTracksMd) {
  // Within the local search's reach it re-finds the track's own place (the
  // two-date Sentinel-2 flight: MD rises there and the global fix confirms it).
  ReinitCandidate c = wrong_far_peak();
  c.distance_px = 2.0;
  EXPECT_FALSE(hopnav::is_jump(c));
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, WithoutAComparableTrackMdOnlyConfirmationGuardsAJump) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;  // lost (no local search), or another matcher's score
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, ALostTrackTakesANearFixButMustConfirmAJump) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;
  c.track_lost = true;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::tentative);
  c.distance_px = 3.0;
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::accepted);
}

TEST(ReinitPolicy, NothingToFallBackToIsAcceptedAtOnce) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;
  c.can_fall_back = false;  // after a frame gap: the flow carried nothing
  EXPECT_EQ(judge_reinit(c, ReinitPolicy{}), ReinitVerdict::accepted);
}

TEST(ReinitPolicy, ThePapersPresetAcceptsEveryGlobalFix) {
  const ReinitPolicy paper{false, -1.0};
  EXPECT_EQ(judge_reinit(wrong_far_peak(), paper), ReinitVerdict::accepted);
}

}  // namespace
