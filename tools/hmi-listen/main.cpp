// hmi-listen: what the user said, as the DATASET.md "hmi-listen" JSON: the words with their
// times, a confidence, and whether the command grammar (generated from the knowledge base)
// covers it; speech outside the grammar is rejected with the best guess and a reason.
//
//   hmi-listen --wav /usr/share/pocketsphinx/test/data/cards/001.wav --json /tmp/said.json
//   hmi-listen --wav put_that_there.wav --kb libplan/kb --json /tmp/said.json
//   hmi-listen --text "put this straw in this cup" --json /tmp/said.json
//   hmi-listen --microphone            (one JSON line per utterance until Ctrl-C)
//   hmi-listen --print-grammar         (the JSGF grammar the knowledge base gives)
//   hmi-listen --wav cmd.wav --user ~/.local/share/stripe-hmi/users/anna   (after hmi-enroll)
//
// Audio: WAV, one channel, any rate (resampled to 16 kHz). Without --kb the bundled knowledge
// base is used, with the taught classes of --learned (default as the plan tool's).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common/bundled.hpp"
#include "common/tool.hpp"
#include "plan/speech_audio.hpp"
#include "plan/speech_grammar.hpp"
#include "plan/speech_recogniser.hpp"
#include "stereo/file_io.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "hmi-listen";
std::atomic<bool> g_interrupted{false};

int Write(const fs::path& json_out, const plan::Utterance& u) {
  const std::string text = plan::UtteranceJson(u).dump(1) + "\n";
  if (json_out.empty()) {
    std::fputs(text.c_str(), stdout);
    return tools::kExitOk;
  }
  if (auto w = stereo::WriteFileAtomically(json_out, text); !w) {
    return tools::BadInput(kTool, w.error().message);
  }
  return tools::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Speech to a command: decodes a recording (or typed text) with the command grammar of the "
      "knowledge base and writes the words, their times and whether it was understood.\n"
      "  e.g. hmi-listen --wav said.wav --json /tmp/said.json",
      kTool};
  fs::path wav, kb, learned, json_out, mllr, user;
  std::string text, device = "default";
  std::vector<std::string> nouns;
  bool microphone = false, print_grammar = false, no_rejection = false;
  double rejection_margin = plan::RecogniserOptions{}.rejection_margin;
  std::size_t anti_words = plan::RecogniserOptions{}.anti_words;
  auto* input = app.add_option_group("input", "what to listen to");
  input->add_option("--wav", wav, "a WAV recording, mono, any rate");
  input->add_option("--text", text, "typed text, through the same grammar");
  input->add_flag("--microphone", microphone,
                  "live ALSA capture, utterances cut by voice activity");
  input->add_flag("--print-grammar", print_grammar, "print the JSGF grammar and exit");
  input->require_option(1);
  app.add_option("--device", device, "ALSA capture device for --microphone");
  app.add_option("--kb", kb, "knowledge-base folder (world.yaml, plan.yaml, domain.yaml)");
  app.add_option("--learned", learned, "taught classes (plan-world/1), read if present");
  app.add_option("--noun", nouns, "an extra speakable noun (a DomainBase label); repeatable");
  app.add_option("--json", json_out, "write the result here (default: stdout)");
  app.add_option("--rejection-margin", rejection_margin,
                 "reject a rejection score below -M (nats per frame against the phone loop; "
                 "docs/speech.md)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--anti-words", anti_words,
                 "competing words of the rejection's competitor search (0: none; docs/speech.md)");
  app.add_flag("--no-rejection", no_rejection, "no phone loop: every answer of the grammar stands");
  app.add_option("--mllr", mllr, "a speaker's MLLR matrix (hmi-enroll)");
  app.add_option("--user", user,
                 "a speaker's enrollment folder (hmi-enroll: DIR/model, else DIR/mllr_matrix)");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;

  if (const int code = tools::CheckOutputFolders(kTool, {json_out}); code >= 0) return code;
  const bool kb_given = !kb.empty();
  if (!kb_given) kb = tools::BundledKnowledge();
  if (!fs::is_directory(kb)) return tools::BadInput(kTool, kb.string() + ": no such folder");
  if (learned.empty()) learned = tools::DefaultLearned(kb, kb_given);
  auto knowledge = plan::LoadKnowledgeBase(kb, learned);
  if (!knowledge) return tools::BadInput(kTool, knowledge.error().message);
  plan::GrammarOptions grammar_options;
  grammar_options.extra_nouns = nouns;

  if (!text.empty() || (wav.empty() && !microphone && !print_grammar)) {
    const plan::CommandGrammar grammar =
        plan::BuildCommandGrammar(*knowledge, nullptr, grammar_options);
    auto matcher = plan::GrammarMatcher::Create(grammar.jsgf);
    if (!matcher) return tools::BadInput(kTool, "the command grammar: " + matcher.error().message);
    return Write(json_out, plan::UnderstandTyped(grammar, **matcher, text));
  }

  // Audio: read and check the file before the model loads (a second).
  plan::SpeechAudio audio;
  if (!wav.empty()) {
    auto read = plan::ReadSpeechWav(wav);
    if (!read) return tools::BadInput(kTool, read.error().message);
    audio = std::move(*read);
  }
  plan::RecogniserOptions options;
  options.rejection_margin = rejection_margin;
  options.anti_words = anti_words;
  options.phone_loop = !no_rejection;
  options.reset_cepstral_mean = !microphone;
  // An enrollment folder: its MAP-adapted model when hmi-enroll --map made one (measured better
  // than MLLR, docs/speech.md), else its MLLR matrix; --mllr names a matrix itself.
  if (!user.empty() && fs::is_directory(user / "model"))
    options.acoustic_model = user / "model";
  else if (!user.empty())
    options.mllr_matrix = user / "mllr_matrix";
  if (!mllr.empty()) options.mllr_matrix = mllr;
  auto recogniser = plan::Recogniser::Create(options);
  if (!recogniser) return tools::BadInput(kTool, recogniser.error().message);
  const plan::CommandGrammar grammar =
      plan::BuildCommandGrammar(*knowledge, nullptr, grammar_options, (*recogniser)->Dictionary());
  for (const std::string& word : grammar.unspeakable) {
    std::fprintf(stderr, "%s: warning: '%s' is not in the pronouncing dictionary: typed only\n",
                 kTool, word.c_str());
  }
  if (print_grammar) {
    std::fputs(grammar.jsgf.c_str(), stdout);
    return tools::kExitOk;
  }
  if (auto set = (*recogniser)->SetGrammar(grammar); !set) {
    return tools::BadInput(kTool, set.error().message);
  }
  if (!wav.empty()) return Write(json_out, (*recogniser)->Decode(audio.samples));

  // Live: each utterance the voice-activity detector cuts is decoded and printed as one line.
  std::signal(SIGINT, [](int) { g_interrupted = true; });
  plan::Recogniser& r = **recogniser;
  plan::VoiceActivity vad({}, [&](std::vector<std::int16_t> samples, double start_s) {
    plan::Utterance u = r.Decode(samples);
    for (plan::SpokenWord& w : u.words) {
      if (w.start) *w.start += start_s;
      if (w.end) *w.end += start_s;
    }
    nlohmann::json j = plan::UtteranceJson(u);
    j["start"] = start_s;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
    if (!json_out.empty()) Write(json_out, u);
  });
  auto captured = plan::CaptureMicrophone(
      device, [&](std::span<const std::int16_t> block) { vad.Push(block); },
      [] { return !g_interrupted.load(); });
  if (!captured) return tools::BadInput(kTool, captured.error().message);
  vad.Flush();
  return tools::kExitOk;
}
