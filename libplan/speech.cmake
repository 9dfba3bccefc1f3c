# libplan/speech.cmake: speech recognition (pocketsphinx) and its fusion with pointing.
#
# plan::speech: the command grammar generated from the knowledge base, the pocketsphinx
# recogniser wrapper with its phone-loop rejection, audio input (WAV through libsndfile,
# resampling through libsamplerate, ALSA capture). A static library of its own so pocketsphinx
# stays out of plan::plan; built for the project's tools and tests, not installed.
#
# Debian's pocketsphinx.pc and sphinxbase.pc name /usr/include/sphinxbase, which does not exist
# (see NOTES-debian12), so the headers and libraries are found by hand. sphinxbase's prim_type.h
# clashes with OpenCV's int64: no source of this library includes OpenCV.
find_path(POCKETSPHINX_INCLUDE_DIR pocketsphinx.h PATH_SUFFIXES pocketsphinx REQUIRED)
find_path(SPHINXBASE_INCLUDE_DIR sphinxbase/cmd_ln.h
  PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE} REQUIRED)
find_library(POCKETSPHINX_LIBRARY pocketsphinx REQUIRED)
find_library(SPHINXBASE_LIBRARY sphinxbase REQUIRED)
find_path(SNDFILE_INCLUDE_DIR sndfile.h REQUIRED)
find_library(SNDFILE_LIBRARY sndfile REQUIRED)
find_path(SAMPLERATE_INCLUDE_DIR samplerate.h REQUIRED)
find_library(SAMPLERATE_LIBRARY samplerate REQUIRED)
find_path(ALSA_INCLUDE_DIR alsa/asoundlib.h REQUIRED)
find_library(ALSA_LIBRARY asound REQUIRED)

# The acoustic model and dictionary of Debian's pocketsphinx-en-us.
set(HMI_SPEECH_MODEL_DIR /usr/share/pocketsphinx/model/en-us CACHE PATH
  "pocketsphinx en-us model folder (holds en-us/ and cmudict-en-us.dict)")

add_library(plan_speech STATIC
  src/speech_anti_words.cpp
  src/speech_audio.cpp
  src/speech_enroll.cpp
  src/speech_enroll_files.cpp
  src/speech_grammar.cpp
  src/speech_graphs.cpp
  src/speech_match.cpp
  src/speech_microphone.cpp
  src/speech_recogniser.cpp
)
add_library(plan::speech ALIAS plan_speech)
set_target_properties(plan_speech PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(plan_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(plan_speech SYSTEM PRIVATE ${POCKETSPHINX_INCLUDE_DIR}
  ${SPHINXBASE_INCLUDE_DIR} ${SPHINXBASE_INCLUDE_DIR}/sphinxbase ${SNDFILE_INCLUDE_DIR}
  ${SAMPLERATE_INCLUDE_DIR} ${ALSA_INCLUDE_DIR})
target_compile_definitions(plan_speech PRIVATE HMI_SPEECH_MODEL_DIR="${HMI_SPEECH_MODEL_DIR}")
target_link_libraries(plan_speech PUBLIC plan::plan nlohmann_json::nlohmann_json
  PRIVATE ${POCKETSPHINX_LIBRARY} ${SPHINXBASE_LIBRARY} ${SNDFILE_LIBRARY} ${SAMPLERATE_LIBRARY}
          ${ALSA_LIBRARY})
hmi_project_target(plan_speech)
