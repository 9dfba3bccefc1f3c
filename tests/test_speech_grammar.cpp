// The command grammar generated from the knowledge base, and typed text through it: every
// command form of docs/speech.md is a sentence, other text is not; a class taught to the
// planner becomes speakable (typed and spoken); a noun the dictionary lacks is left out of the
// spoken grammar and named, but stays typeable.
#include <gtest/gtest.h>

#include <algorithm>

#include "plan/speech_grammar.hpp"
#include "plan/speech_recogniser.hpp"
#include "plan_fixtures.hpp"
#include "speech_corpus.hpp"
#include "temp_folder.hpp"

namespace {

using plan::testing::LoadBundled;
using plan::testing::MakePlanner;

struct Typed {
  plan::CommandGrammar grammar;
  std::unique_ptr<plan::GrammarMatcher> matcher;
  explicit Typed(const plan::KnowledgeBase& kb, const plan::DomainBase* domain = nullptr) {
    grammar = plan::BuildCommandGrammar(kb, domain);
    auto m = plan::GrammarMatcher::Create(grammar.jsgf);
    EXPECT_TRUE(m) << m.error().message << "\n" << grammar.jsgf;
    if (m) matcher = std::move(*m);
  }
  plan::Utterance Say(const std::string& text) const {
    return plan::UnderstandTyped(grammar, *matcher, text);
  }
};

// Every corpus sentence (each command form once) is in the bundled knowledge base's grammar.
TEST(SpeechGrammar, EveryCommandFormIsASentence) {
  const Typed typed(LoadBundled());
  for (const auto* set :
       {&plan::testing::CommandCorpus(), &plan::testing::InGrammarTuning(),
        &plan::testing::InGrammarHeldOut(), &plan::testing::InGrammarFreshHeldOut(),
        &plan::testing::InGrammarThirdHeldOut(), &plan::testing::InGrammarNearMissTuning(),
        &plan::testing::InGrammarFourthHeldOut(), &plan::testing::InGrammarFifthHeldOut()}) {
    for (const std::string& s : *set) EXPECT_TRUE(typed.Say(s).understood) << s;
  }
}

// The out-of-grammar test sentences are not sentences of the grammar (else rejection figures
// would count right answers as misses).
TEST(SpeechGrammar, OutOfGrammarSentencesAreNotSentences) {
  const Typed typed(LoadBundled());
  for (const auto* set :
       {&plan::testing::OutOfGrammarTuning(), &plan::testing::OutOfGrammarHeldOut(),
        &plan::testing::OutOfGrammarFreshHeldOut(), &plan::testing::OutOfGrammarThirdHeldOut(),
        &plan::testing::OutOfGrammarNearMissTuning(), &plan::testing::OutOfGrammarFourthHeldOut(),
        &plan::testing::OutOfGrammarFifthHeldOut()}) {
    for (const std::string& s : *set) {
      const plan::Utterance u = typed.Say(s);
      EXPECT_FALSE(u.understood) << s;
      EXPECT_TRUE(stereo::testing::Contains(u.reason, "out of grammar")) << s;
    }
  }
}

// Verbs come from the PlanBase (words and one-word composite names), nouns from the WorldBase's
// common and specific tiers; shape classes and primitives are not speakable.
TEST(SpeechGrammar, VocabularyFollowsTheKnowledgeBase) {
  const plan::CommandGrammar g = plan::BuildCommandGrammar(LoadBundled(), nullptr);
  for (const char* verb : {"put", "set", "move", "bring", "carry", "pick", "take", "lift", "place",
                           "give", "hand", "pour", "grasp"}) {
    EXPECT_TRUE(std::count(g.verbs.begin(), g.verbs.end(), verb)) << verb;
  }
  for (const char* noun : {"cup", "straw", "book", "box", "plate", "my cup"}) {
    EXPECT_TRUE(std::count(g.nouns.begin(), g.nouns.end(), noun)) << noun;
  }
  for (const char* absent : {"cylindrical", "object", "transport", "retreat", "box like"}) {
    EXPECT_FALSE(std::count(g.nouns.begin(), g.nouns.end(), absent)) << absent;
    EXPECT_FALSE(std::count(g.verbs.begin(), g.verbs.end(), absent)) << absent;
  }
  EXPECT_TRUE(g.unspeakable.empty());
}

// The planner's form joins a spoken multi-word class name ("my cup" -> my-cup); typed planner
// text ("my-cup") reads the same; articles follow the noun ("an apple", not "a apple").
TEST(SpeechGrammar, PlannerFormAndArticles) {
  const Typed typed(LoadBundled());
  const plan::Utterance u = typed.Say("Bring my-cup next to the book.");
  ASSERT_TRUE(u.understood) << u.reason;
  EXPECT_EQ(u.text, "bring my cup next to the book");
  EXPECT_EQ(u.command, "bring my-cup next to the book");
  ASSERT_EQ(u.words.size(), 7u);
  EXPECT_FALSE(u.words[0].start.has_value());
  EXPECT_TRUE(typed.Say("that is an apple").understood);
  EXPECT_FALSE(typed.Say("that is a apple").understood);
  EXPECT_FALSE(typed.Say("this is an cup").understood);
  const plan::Utterance none = typed.Say("  ");
  EXPECT_FALSE(none.understood);
  EXPECT_EQ(none.reason, "nothing was said");
}

// A class the planner is taught ("a thermos is a bottle") is a noun of the next grammar; before
// that, "pick up the thermos" is not a command. Spoken (flite slt), the new grammar decodes it.
TEST(SpeechGrammar, TaughtNounBecomesSpeakable) {
  plan::Planner planner = MakePlanner();
  EXPECT_FALSE(Typed(planner.Knowledge()).Say("pick up the thermos").understood);
  const plan::Reply taught = planner.Say("a thermos is a bottle");
  ASSERT_TRUE(planner.Knowledge().world.Has("thermos")) << plan::WhyTrace(taught);
  const Typed after(planner.Knowledge());
  EXPECT_TRUE(after.Say("pick up the thermos").understood);
  EXPECT_TRUE(after.Say("this is a thermos").understood);

  auto recogniser = plan::Recogniser::Create();
  ASSERT_TRUE(recogniser) << recogniser.error().message;
  const plan::CommandGrammar g =
      plan::BuildCommandGrammar(planner.Knowledge(), nullptr, {}, (*recogniser)->Dictionary());
  ASSERT_TRUE((*recogniser)->SetGrammar(g));
  stereo::testing::TempFolder folder;
  const auto wav = folder / "thermos.wav";
  ASSERT_TRUE(plan::testing::Synthesise({"flite", "slt"}, "pick up the thermos", wav));
  auto audio = plan::ReadSpeechWav(wav);
  ASSERT_TRUE(audio) << audio.error().message;
  const plan::Utterance u =
      (*recogniser)->Decode(plan::testing::Condition(audio->samples, INFINITY, 1));
  EXPECT_EQ(u.best_guess, "pick up the thermos");
  EXPECT_TRUE(u.understood) << u.reason;
}

// A taught noun the pronouncing dictionary lacks is left out of the spoken grammar and named in
// `unspeakable` (the documented fallback); typed, it is a command; SetGrammar refuses a grammar
// that would use it, naming the word.
TEST(SpeechGrammar, NounMissingFromTheDictionaryIsTypedOnly) {
  plan::Planner planner = MakePlanner();
  planner.Say("a zorbleflax is a cup");
  ASSERT_TRUE(planner.Knowledge().world.Has("zorbleflax"));
  auto recogniser = plan::Recogniser::Create();
  ASSERT_TRUE(recogniser) << recogniser.error().message;
  const plan::CommandGrammar spoken =
      plan::BuildCommandGrammar(planner.Knowledge(), nullptr, {}, (*recogniser)->Dictionary());
  EXPECT_EQ(spoken.unspeakable, std::vector<std::string>{"zorbleflax"});
  EXPECT_TRUE((*recogniser)->SetGrammar(spoken));
  EXPECT_TRUE(Typed(planner.Knowledge()).Say("put the zorbleflax there").understood);
  const plan::CommandGrammar typed = plan::BuildCommandGrammar(planner.Knowledge(), nullptr);
  auto refused = (*recogniser)->SetGrammar(typed);
  ASSERT_FALSE(refused);
  EXPECT_TRUE(stereo::testing::Contains(refused.error().message, "'zorbleflax'"));
}

// A DomainBase label ("blob:1 is a mug" before mug is a class) is a noun of the grammar.
TEST(SpeechGrammar, DomainLabelIsANoun) {
  plan::Planner planner = MakePlanner();
  planner.Say("blob:1 is a kettle");
  const Typed typed(planner.Knowledge(), &planner.Domain());
  EXPECT_TRUE(typed.Say("move the kettle here").understood);
  EXPECT_FALSE(Typed(planner.Knowledge()).Say("move the kettle here").understood);
}

// The matcher follows the JSGF graph exactly: prefixes, whole sentences, a broken grammar.
TEST(SpeechGrammar, MatcherOnAHandWrittenGrammar) {
  auto m = plan::GrammarMatcher::Create(
      "#JSGF V1.0; grammar t; public <s> = go <d> [meters]; <d> = one | two;");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE((*m)->Accepts({"go", "one"}));
  EXPECT_TRUE((*m)->Accepts({"go", "two", "meters"}));
  EXPECT_EQ((*m)->AcceptedPrefix({"go"}), 1u);
  EXPECT_EQ((*m)->AcceptedPrefix({"go", "three"}), 1u);
  EXPECT_EQ((*m)->AcceptedPrefix({"stop"}), 0u);
  EXPECT_FALSE(plan::GrammarMatcher::Create("#JSGF V1.0; grammar t; public <s> = (go;"));
}

}  // namespace
