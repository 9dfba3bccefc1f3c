// The recogniser's word graphs (speech_recogniser.cpp): the command grammar compiled with
// non-rhotic pronunciation variants, and the competitor graph of the rejection's fourth round,
// the commands with anti-words allowed inside them; and the word helpers both need. This file
// includes no OpenCV: sphinxbase's int64 clashes with OpenCV's.
#pragma once

#include <fsg_model.h>
#include <pocketsphinx.h>

#include <cstddef>
#include <string>
#include <vector>

namespace plan::speech_graphs {

// Segment words that are no words: <sil>, <s>, </s>, [NOISE], (NULL), the empty one.
bool IsFiller(const std::string& word);

// "can(2)" -> "can".
std::string BaseWord(const std::string& word);

// WORD's first pronunciation with a word-final R after a vowel said as a schwa ("there" DH EH R
// -> DH EH AH), as a non-rhotic speaker says it; empty when it has none.
std::string NonRhoticPronunciation(const std::string& phones);

// The dictionary's pronunciation of WORD ("DH EH R"); empty when it has none.
std::string LookUp(ps_decoder_t* ps, const std::string& word);

// JSGF compiled as ps_set_jsgf_string does (the public rule, the decoder's -lw), with (VARIANTS)
// each word's non-rhotic pronunciation added to the dictionary as WORD(k) and to the graph as an
// alternative of WORD. Null when the grammar does not compile.
fsg_model_t* CompileWithNonRhoticVariants(ps_decoder_t* ps, const std::string& jsgf, bool variants);

// COMMANDS with ANTI_WORDS allowed inside a command, anti-word k at LOGP[k] (see the
// definition); a new graph, which the caller frees.
fsg_model_t* WithAntiWords(fsg_model_t* commands, const std::vector<std::string>& anti_words,
                           const std::vector<int32>& logp);

// The first COUNT words of FrequentEnglishWords() that the dictionary pronounces with at least
// MIN_PHONES phones, other than GRAMMAR's words and words whose first pronunciation is fewer
// than MIN_DISTANCE phones (substituted, inserted or deleted; at least 1) from a pronunciation
// of one of them (1: not pronounced like one; 2: not within one phone of one).
std::vector<std::string> AntiWords(ps_decoder_t* ps, fsg_model_t* grammar, std::size_t count,
                                   std::size_t min_phones, std::size_t min_distance);

// The dictionary's pronunciation of WORD in phones (none where it has none).
std::size_t PhoneCount(ps_decoder_t* ps, const std::string& word);

}  // namespace plan::speech_graphs
