// Pair precision and recall of each matcher on the renderer's truth segments (seeds 500..519),
// with the paper's constraints and with the working volume.
#include "match_fixtures.hpp"

using namespace match_fixtures;  // NOLINT: the matcher suites share one set of fixtures

namespace {

struct Expectation {
  const char* name;
  Matcher matcher;
  stereo::ConflictRule conflict;
  double precision, recall;
};

void ExpectAccuracy(const char* config,
                    const std::function<MatchOptions(const TruthScene&)>& make_options,
                    std::initializer_list<Expectation> expectations) {
  for (const Expectation& e : expectations) {
    const Score score = Evaluate(e.matcher, [&](const TruthScene& scene) {
      MatchOptions options = make_options(scene);
      options.conflict = e.conflict;
      return options;
    });
    Report(config, e.name, score);
    EXPECT_GE(score.precision(), e.precision) << e.name;
    EXPECT_GE(score.recall(), e.recall) << e.name;
  }
}

}  // namespace

// The paper's window is too wide for this rig: disparities span 52..107 px against a 16 px
// stripe spacing, every full-height table stripe has 5 to 8 candidates alike in y and length,
// and the x penalty picks the least disparity. A quarter of the true pairs also fail the
// end-point rule. Scores: about 0.60 / 0.47 (paper), 0.59 / 0.46 (paper, lower penalty, and
// assignment), 0.63 / 0.49 (ordered); a broken matcher falls far below even these.
TEST(MatchAccuracy, PaperConstraints) {
  using stereo::ConflictRule;
  ExpectAccuracy("paper window", PaperOptions,
                 {{"paper", Matcher::kPaper, ConflictRule::kRegret, 0.55, 0.42},
                  {"paper-lower", Matcher::kPaper, ConflictRule::kLowerPenalty, 0.54, 0.41},
                  {"assignment", Matcher::kAssignment, ConflictRule::kRegret, 0.54, 0.41},
                  {"ordered", Matcher::kOrdered, ConflictRule::kRegret, 0.59, 0.44}});
}

// Inside the working volume a left segment keeps one or two candidates and the best matchers
// reach (nearly) every true pair a one-to-one matcher can: precision 0.998, recall 0.960 (the
// paper's matcher with the lower-penalty rule), 0.997 / 0.959 (ordered), 0.986 / 0.951
// (assignment). The regret rule lets a segment with a single (wrong) candidate evict the right
// one: 0.93 / 0.90.
TEST(MatchAccuracy, WorkingVolume) {
  using stereo::ConflictRule;
  ExpectAccuracy("working volume", VolumeOptions,
                 {{"paper", Matcher::kPaper, ConflictRule::kRegret, 0.90, 0.87},
                  {"paper-lower", Matcher::kPaper, ConflictRule::kLowerPenalty, 0.99, 0.955},
                  {"assignment", Matcher::kAssignment, ConflictRule::kRegret, 0.98, 0.945},
                  {"ordered", Matcher::kOrdered, ConflictRule::kRegret, 0.99, 0.955}});
}
