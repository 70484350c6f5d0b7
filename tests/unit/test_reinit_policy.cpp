#include <gtest/gtest.h>

#include <limits>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/localizer/reinit_policy.hpp"

namespace {

using hopnav::judge_reinit;
using hopnav::LocalizerOptions;
using hopnav::ReinitCandidate;
using hopnav::ReinitVerdict;

// A global fix `distance_px` from a track the flow holds, whose own place
// this frame's local search scored `track_md`.
ReinitCandidate peak(double distance_px, double md, double track_md) {
  ReinitCandidate c;
  c.distance_px = distance_px;
  c.reach_px = 20.0;
  c.md = md;
  c.track_md_known = true;
  c.track_md = track_md;
  c.can_fall_back = true;
  return c;
}

LocalizerOptions without_margin() {
  LocalizerOptions o;
  o.reinit_jump_md_margin = 0.0;
  return o;
}

// Figures of the 250 Mpx mosaic flight (two-date patch, frame 843): the
// track's own place scored MD 0.508 this frame (rejected only as an MD rise),
// the global peak 718 m away (2,258 px at 3.15 px/m) 0.696.
ReinitCandidate wrong_far_peak() { return peak(2258.0, 0.696, 0.508); }

TEST(ReinitPolicy, AFarPeakThatMatchesWorseThanTheTrackIsRefused) {
  EXPECT_EQ(judge_reinit(wrong_far_peak(), LocalizerOptions{}), ReinitVerdict::refused);
}

TEST(ReinitPolicy, AFarPeakMustMatchClearlyBetterThanTheTrack) {
  // Frame 847 of the same flight: a wrong peak 1.3 km off scored 0.541, the
  // track's place 0.705 (HOG itself preferred the wrong place, by 0.164).
  ReinitCandidate c = peak(4052.0, 0.541, 0.705);
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::refused);
  // With no margin, better is enough.
  EXPECT_EQ(judge_reinit(c, without_margin()), ReinitVerdict::tentative);
  c.md = c.track_md + 0.001;
  EXPECT_EQ(judge_reinit(c, without_margin()), ReinitVerdict::refused) << "worse keeps the track";
  c.md = c.track_md - 0.25;
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::tentative) << "beyond the margin";
}

TEST(ReinitPolicy, AFarPeakThatMatchesBetterIsTentative) {
  // The demo's 500 m kidnapping: the right place 56 px away scored 0.282,
  // the track's place 0.722.
  const ReinitCandidate c = peak(56.0, 0.282, 0.722);
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, ANearFixIsNotHeldToTheTracksMd) {
  // Within the local search's reach it re-finds the track's own place (the
  // two-date Sentinel-2 flight: MD rises there and the global fix confirms it).
  ReinitCandidate c = wrong_far_peak();
  c.distance_px = 2.0;
  EXPECT_FALSE(hopnav::is_jump(c));
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, WithoutAComparableTrackMdOnlyConfirmationGuardsAJump) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;  // lost (no local search), or another matcher's score
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, ALostTrackTakesANearFixButMustConfirmAJump) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;
  c.track_lost = true;
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::tentative);
  c.distance_px = 3.0;
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::accepted);
}

TEST(ReinitPolicy, NothingToFallBackToIsAcceptedAtOnce) {
  ReinitCandidate c = wrong_far_peak();
  c.track_md_known = false;
  c.can_fall_back = false;  // after a frame gap: the flow carried nothing
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::accepted);
}

// CFOG's jumps (its score is no MD to hold against the track's), in figures
// of the standard flights: levir-low frame 88, a wrong peak 217 px away at
// PSR 4.04; levir-2date seed 3 frame 677, the right place 957 px from a wrong
// track at PSR 9.97.
ReinitCandidate cfog_jump(double psr) {
  ReinitCandidate c = peak(957.0, 0.911, 1.0);
  c.track_md_known = false;
  c.track_lost = true;
  c.psr = psr;
  return c;
}

TEST(ReinitPolicy, AJumpMustStandOutOfItsSearchAreaMoreThanALocalFix) {
  EXPECT_EQ(judge_reinit(cfog_jump(4.04), LocalizerOptions{}), ReinitVerdict::indistinct);
  EXPECT_EQ(judge_reinit(cfog_jump(9.97), LocalizerOptions{}), ReinitVerdict::tentative);
  LocalizerOptions off;
  off.reinit_jump_min_psr = 0.0;
  EXPECT_EQ(judge_reinit(cfog_jump(4.04), off), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, ANearFixOrOneWithoutAPsrIsNotHeldToTheJumpsPsr) {
  ReinitCandidate near = cfog_jump(4.04);
  near.distance_px = 3.0;  // re-finds the lost track's own place
  EXPECT_EQ(judge_reinit(near, LocalizerOptions{}), ReinitVerdict::accepted);
  ReinitCandidate unknown = cfog_jump(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(judge_reinit(unknown, LocalizerOptions{}), ReinitVerdict::tentative);
}

TEST(ReinitPolicy, BothTestsHoldAJumpOnHogsScale) {
  // Distinct enough, but no better than the track's place by the MD margin.
  ReinitCandidate c = wrong_far_peak();
  c.psr = 9.0;
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::refused);
  // Better by the margin, but not distinct.
  c = peak(56.0, 0.282, 0.722);
  c.psr = 4.5;
  EXPECT_EQ(judge_reinit(c, LocalizerOptions{}), ReinitVerdict::indistinct);
}

TEST(ReinitPolicy, ThePapersPresetAcceptsEveryGlobalFix) {
  const LocalizerOptions paper = hopnav::HopConfig::from_preset("paper").localizer;
  EXPECT_EQ(judge_reinit(wrong_far_peak(), paper), ReinitVerdict::accepted);
  EXPECT_EQ(judge_reinit(cfog_jump(3.0), paper), ReinitVerdict::accepted);
}

}  // namespace
