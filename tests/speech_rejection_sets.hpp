// The sentences of the rejection tuning and held-out sets (docs/speech.md, "Rejection"): in and
// out of the bundled grammar, each set written before anything was measured on it. Included by
// speech_corpus.hpp.
#pragma once

#include <string>
#include <vector>

namespace plan::testing {

// Sentences the grammar does not cover: everyday talk and near misses that share its words.
inline const std::vector<std::string>& OutOfGrammarTuning() {
  static const std::vector<std::string> kSet = {
      "what time is it",
      "the weather is nice today",
      "could you open the window please",
      "i would like a cup of tea",
      "turn on the television",
      "where did i leave my glasses",
      "call my daughter tonight",
      "that was a very good film",
      "put the kettle under the table",
      "move it a little further to the left",
      "how are you doing this morning",
      "remind me to take my pills",
      // added with the batch-CMN front end (2026-12-12)
      "let us go for a walk",
      "the cat is sleeping on the sofa",
      "put the milk back in the fridge",
      "give me a minute please",
      "this soup is too hot",
      "tell me a story",
      "where is the bathroom",
      "i cannot find my keys",
      "pick a card from the deck",
      "the book is on the shelf",
      "lock the front door",
      "set an alarm for six",
      "thank you very much",
  };
  return kSet;
}
// A near-miss tuning addition (2026-12-13, fourth round), for the tuning voices (flite awb,
// espeak-ng en-us): 30 + 30 sentences; out of grammar: 23 near misses (a command with one or two
// words the grammar lacks, the kind the held-out sets showed hardest) and 7 questions and chatter.
inline const std::vector<std::string>& InGrammarNearMissTuning() {
  static const std::vector<std::string> kSet = {
      "put the can on the book",
      "put that next to the box",
      "move the bottle there",
      "move this into my cup",
      "bring the straw onto the plate",
      "bring that there",
      "carry the spoon here",
      "carry my cup next to the book",
      "place the plate on the box",
      "place this there",
      "set the spoon into the cup",
      "set the book here",
      "pick up the bottle",
      "pick the can up",
      "pick up this spoon",
      "take the spoon",
      "take this bottle",
      "lift the book",
      "grasp the can",
      "give me the straw",
      "give the box to me",
      "hand me the spoon",
      "hand the cup to me",
      "pour the bottle into the cup",
      "pour that into my cup",
      "that is a box",
      "this is a plate",
      "a lid is a plate",
      "a fork is a spoon",
      "that is a can",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarNearMissTuning() {
  static const std::vector<std::string> kSet = {
      "pick up the cushion",
      "put the spoon in the dishwasher",
      "hand me the screwdriver",
      "give me the sugar",
      "take the trash",
      "move the box onto the desk",
      "bring the plate downstairs",
      "put the cup behind the book",
      "lift the bucket",
      "carry the bottle into the garage",
      "place the book by the box",
      "set the can below the plate",
      "pour the tea into my cup",
      "grasp the rope",
      "give me the honey",
      "pick up the shirt",
      "hand me my hat",
      "take the ticket",
      "move the spoon away from me",
      "bring the cup slowly",
      "put the plate between the boxes",
      "push the box",
      "hold the cup",
      "what day is it",
      "someone knocked at the door",
      "merry christmas",
      "the car will not start",
      "lunch smells good",
      "sorry about that",
      "how old are you",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarHeldOut() {
  static const std::vector<std::string> kSet = {
      "good morning everybody",
      "i am feeling rather tired",
      "switch off the lights in the kitchen",
      "the train leaves at seven",
      "can you hear me now",
      "my brother lives in london",
      "throw the ball over the fence",
      "please read me the newspaper",
      "we need more milk and bread",
      "wash the dishes after dinner",
      "is it going to rain tomorrow",
      "play some music for me",
      "the doctor comes on friday",
      "open the door for the nurse",
      "clean the table with a cloth",
      // added 2026-12-12 before any result on them was looked at
      "what is for lunch today",
      "my back hurts a little",
      "put the flowers in a vase",
      "give the dog his dinner",
      "this is not what i wanted",
      "take a seat over there",
      "bring me a glass of water",
      "the meeting starts at noon",
      "do you know where my phone is",
      "move the chair closer to the window",
      "how much does it cost",
      "i will be back in ten minutes",
      "pour some juice for the children",
      "the garden looks lovely",
      "stop the music",
      "that is a beautiful picture",
      "we are out of coffee",
      "please turn the radio down",
      "hand me the remote control",
      "she called yesterday evening",
  };
  return kSet;
}
// In-grammar sentences for rejection thresholds: a tuning half and a held-out half.
inline const std::vector<std::string>& InGrammarTuning() {
  static const std::vector<std::string> kSet = {
      "put that there",
      "move the cup here",
      "pick up the book",
      "give me that",
      "this is a cup",
      "a mug is a cup",
      "pour this into that cup",
      "put the spoon on the plate",
      "stop",
      "yes",
      "take the can",
      "bring my cup there",
      // added with the batch-CMN front end (2026-12-12)
      "put the bottle next to the box",
      "set that here",
      "move this onto the plate",
      "carry the book into the box",
      "place my cup there",
      "pick the spoon up",
      "lift that bottle",
      "hand me the straw",
      "give the plate to me",
      "pour that can into my cup",
      "that is a spoon",
      "a jar is a bottle",
      "retry",
  };
  return kSet;
}
inline const std::vector<std::string>& InGrammarHeldOut() {
  static const std::vector<std::string> kSet = {
      "put this straw in this cup",
      "move my cup next to the box",
      "pick this up",
      "hand me the bottle",
      "that is my cup",
      "a glass is a cup",
      "carry the plate here",
      "pour the bottle into my cup",
      "place that on the book",
      "cancel",
      "no",
      "lift the appliance",
      "set the can there",
      "this is a fork",
      "grasp that",
      // added 2026-12-12 before any result on them was looked at
      "put the cup on the plate",
      "move that next to my cup",
      "bring the spoon here",
      "carry this there",
      "set the bottle onto the box",
      "place the straw into the cup",
      "pick up this",
      "pick that up",
      "take my cup",
      "lift the box",
      "grasp the bottle",
      "give me the can",
      "hand the book to me",
      "pour the can in the cup",
      "this is a spoon",
      "that is a knife",
      "a flask is a bottle",
      "a bowl is a cup",
      "open",
      "close",
  };
  return kSet;
}

// A second held-out set, written 2026-12-13 before anything was measured on it, after the first
// held-out set above had been looked at many times: 30 + 30 new sentences, spoken by the first
// held-out set's voices and flite rms, which no rejection set used before. Out of grammar: near
// misses with words the grammar lacks, questions and chatter.
inline const std::vector<std::string>& InGrammarFreshHeldOut() {
  static const std::vector<std::string> kSet = {
      "put the book next to the plate",
      "move the spoon into the box",
      "bring that here",
      "carry my cup onto the plate",
      "place the can there",
      "set this on the book",
      "pick up the straw",
      "pick the bottle up",
      "take that",
      "lift the plate",
      "grasp the spoon",
      "give me the book",
      "hand me that",
      "give the spoon to me",
      "pour that bottle into the cup",
      "this is a bottle",
      "that is a plate",
      "this is my cup",
      "that is an orange",
      "a tumbler is a cup",
      "a tray is a plate",
      "a jug is a bottle",
      "move the box next to the book",
      "put the straw into my cup",
      "place this onto the box",
      "carry the can here",
      "bring the book there",
      "set that next to the bottle",
      "take the straw",
      "hand me this spoon",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarFreshHeldOut() {
  static const std::vector<std::string> kSet = {
      "put the towel on the chair",
      "move the lamp over there",
      "pick up the newspaper",
      "give me the salt please",
      "bring my shoes here",
      "take the rubbish out",
      "put that in the sink",
      "pour some milk into my cup",
      "hand me the scissors",
      "place the box on the floor",
      "what is that",
      "where is my cup",
      "can you pick this up",
      "is this a cup",
      "how do i turn this on",
      "which one is mine",
      "no not that one",
      "wait a second",
      "hold on",
      "never mind",
      "i think it is raining",
      "the children are at school",
      "we had pasta for dinner",
      "my sister is visiting next week",
      "the bus was late again",
      "have you seen my glasses",
      "open the curtains please",
      "do not touch that",
      "lift the heavy box carefully",
      "put it down gently",
  };
  return kSet;
}

// A third held-out set, written 2026-12-13 before anything was measured on it, after the second
// had been measured once (docs/speech.md, third round): 30 + 30 new sentences for the same four
// voices; out of grammar: 20 near misses (a command with a word or two the grammar lacks), which
// the second set showed to be the hardest kind, and 10 questions and chatter.
inline const std::vector<std::string>& InGrammarThirdHeldOut() {
  static const std::vector<std::string> kSet = {
      "put my cup on the book",
      "put the plate into the box",
      "move the can onto the book",
      "move that there",
      "bring this next to the plate",
      "carry the spoon next to the box",
      "place the bottle here",
      "set the plate on the book",
      "pick up my cup",
      "pick up the can",
      "pick the plate up",
      "pick that bottle up",
      "take the book",
      "take this spoon",
      "lift my cup",
      "grasp the straw",
      "give me the bottle",
      "give me this",
      "hand me the plate",
      "give the can to me",
      "pour the bottle into that cup",
      "pour this can in my cup",
      "this is a box",
      "that is a straw",
      "this is an apple",
      "a knife is a spoon",
      "a kettle is a bottle",
      "a pan is a plate",
      "a vase is a bottle",
      "that is a bowl",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarThirdHeldOut() {
  static const std::vector<std::string> kSet = {
      "put the cup in the cupboard",
      "move the plate to the kitchen",
      "bring me my glasses",
      "pick up the towel",
      "take the knife away",
      "give me the bread",
      "hand me the pepper",
      "put the book under the box",
      "place the bottle behind the box",
      "carry the plate to the table",
      "set the cup down here",
      "pour the water into my cup",
      "lift the basket",
      "grab the bottle",
      "put this straw in the bag",
      "move my cup to the left",
      "give the spoon to my wife",
      "pick up those",
      "put them there",
      "this is my coffee",
      "what is in the box",
      "is that my cup",
      "where did you put the spoon",
      "can i have a drink",
      "not that one the other one",
      "good night",
      "see you later",
      "i am hungry",
      "the phone is ringing",
      "let me think about it",
  };
  return kSet;
}

// A fourth held-out set, written 2026-12-13 (fourth round) before anything was measured on it and
// before any rule of that round was tried, after the first three had been seen: 30 + 30 new
// sentences for the second and third sets' four voices; out of grammar: 24 near misses (a command
// with a word the grammar lacks) and 6 questions and chatter, with words no other set uses.
inline const std::vector<std::string>& InGrammarFourthHeldOut() {
  static const std::vector<std::string> kSet = {
      "put the spoon next to my cup",
      "put this on the box",
      "move the straw here",
      "move my cup into the box",
      "bring the plate there",
      "bring this onto the book",
      "carry that next to the plate",
      "carry the bottle there",
      "place the book into the box",
      "place the spoon here",
      "set the straw there",
      "set my cup on the plate",
      "pick up the plate",
      "pick the box up",
      "pick up that spoon",
      "take the plate",
      "take that bottle",
      "lift the spoon",
      "grasp the book",
      "give me the plate",
      "give the book to me",
      "hand me the can",
      "hand the straw to me",
      "pour the can into that cup",
      "pour my cup into the bottle",
      "that is a book",
      "this is a can",
      "a pot is a bottle",
      "a tin is a can",
      "this is an orange",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarFourthHeldOut() {
  static const std::vector<std::string> kSet = {
      "pick up the pillow",
      "put the spoon in the drawer",
      "hand me the hammer",
      "give me the blanket",
      "take the candle",
      "move the bottle onto the counter",
      "bring the book upstairs",
      "put the cup beside the plate",
      "lift the suitcase",
      "carry the box outside",
      "place the can near the book",
      "set the plate beneath the box",
      "pour the soda into my cup",
      "grasp the handle",
      "give me the ladle",
      "pick up the sock",
      "hand me my jacket",
      "take the umbrella",
      "move the cup toward me",
      "bring the bottle quickly",
      "put the book against the box",
      "drop the spoon",
      "fetch the cup",
      "put the straw into the blue cup",
      "why is the sky blue",
      "who wrote this song",
      "happy birthday grandma",
      "the engine sounds strange",
      "is breakfast ready",
      "excuse me sir",
  };
  return kSet;
}

// A fifth held-out set, written 2026-12-13 (fifth round) before anything was measured on it and
// before any rule of that round was tried, after the first four had been seen: 30 + 30 new
// sentences for the second to fourth sets' four voices; out of grammar: 24 near misses (a
// command with one word the grammar lacks) and 6 questions and chatter, with words no other set
// uses.
inline const std::vector<std::string>& InGrammarFifthHeldOut() {
  static const std::vector<std::string> kSet = {
      "put the straw next to the can",
      "put that onto the book",
      "move the bottle into the box",
      "move this next to the can",
      "bring my cup onto the book",
      "bring the straw here",
      "carry the box there",
      "carry this onto the plate",
      "place the cup next to the bottle",
      "place that in the box",
      "set the can on the box",
      "set this here",
      "pick up the box",
      "pick the straw up",
      "pick up this bottle",
      "take the box",
      "take that cup",
      "lift the can",
      "grasp my cup",
      "give me the spoon",
      "give the cup to me",
      "hand me the book",
      "hand the plate to me",
      "pour the bottle into this cup",
      "pour that can into the cup",
      "that is a bottle",
      "this is a straw",
      "this is a knife",
      "a pencil is a straw",
      "a bowl is a plate",
  };
  return kSet;
}
inline const std::vector<std::string>& OutOfGrammarFifthHeldOut() {
  static const std::vector<std::string> kSet = {
      "pick up the magazine",
      "put the spoon in the oven",
      "hand me the wrench",
      "give me the napkin",
      "take the envelope",
      "move the plate onto the stool",
      "bring the cup inside",
      "put the box alongside the book",
      "lift the crate",
      "carry the bottle home",
      "place the spoon inside the box",
      "set the book upon the box",
      "pour the lemonade into my cup",
      "grasp the rail",
      "give me the mustard",
      "pick up the glove",
      "hand me my scarf",
      "take the medicine",
      "move the can backwards",
      "bring the spoon first",
      "put the bottle opposite the box",
      "shake the bottle",
      "wipe the plate",
      "squeeze the bottle",
      "what a lovely afternoon",
      "turn up the heating",
      "where are my slippers",
      "did the postman come",
      "i need a nap",
      "thanks a lot",
  };
  return kSet;
}

}  // namespace plan::testing
