# tests/speech.cmake: speech recognition (pocketsphinx) and its fusion with pointing.
# Real pocketsphinx everywhere: the recordings of pocketsphinx-testdata and speech synthesised at
# test time with flite and espeak-ng (Debian packages of scripts/setup.sh).
set(HMI_POCKETSPHINX_TESTDATA /usr/share/pocketsphinx/test/data)
# The rejection test synthesises and decodes about 600 recordings (the tuning half in three
# voices, the first and sixth held-out sets; sets 2-5, about 960 more, are a disabled test run by
# hand), the competitor search's third decode on most of them, in two threads: 270 s alone on a
# quiet 2-core machine (all six sets: 1059 s at a load of about 3), so 1200 s.
hmi_add_test(test_speech_corpus SOURCES test_speech_corpus.cpp LIBS plan::speech plan::plan
  TIMEOUT 1200 COST 1000)
hmi_add_test(test_speech_grammar SOURCES test_speech_grammar.cpp LIBS plan::speech plan::plan)
hmi_add_test(test_speech_testdata SOURCES test_speech_testdata.cpp LIBS plan::speech plan::plan)
target_compile_definitions(test_speech_testdata PRIVATE
  HMI_POCKETSPHINX_TESTDATA="${HMI_POCKETSPHINX_TESTDATA}")
# Word times against espeak-ng's own word events (its library, not the command).
find_path(ESPEAK_NG_INCLUDE_DIR espeak-ng/speak_lib.h REQUIRED)
find_library(ESPEAK_NG_LIBRARY espeak-ng REQUIRED)
hmi_add_test(test_speech_times SOURCES test_speech_times.cpp
  LIBS plan::speech plan::plan ${ESPEAK_NG_LIBRARY})
target_include_directories(test_speech_times SYSTEM PRIVATE ${ESPEAK_NG_INCLUDE_DIR})
hmi_add_test(test_speech_tool SOURCES test_speech_tool.cpp
  LIBS plan::speech plan::plan nlohmann_json::nlohmann_json)
target_compile_definitions(test_speech_tool PRIVATE HMI_LISTEN="$<TARGET_FILE:hmi-listen>")
add_dependencies(test_speech_tool hmi-listen)
hmi_add_test(test_speech_audio SOURCES test_speech_audio.cpp LIBS plan::speech plan::plan)
# Enrollment: one espeak-ng voice enrolled at test time through hmi-enroll (sphinxtrain's bw and
# mllr_solve), measured on the held-out corpus; the tool's bad input.
hmi_add_test(test_speech_enroll SOURCES test_speech_enroll.cpp
  LIBS plan::speech plan::plan nlohmann_json::nlohmann_json)
target_compile_definitions(test_speech_enroll PRIVATE HMI_ENROLL="$<TARGET_FILE:hmi-enroll>"
  HMI_LISTEN="$<TARGET_FILE:hmi-listen>" HMI_SPEECH_MODEL_DIR="${HMI_SPEECH_MODEL_DIR}")
add_dependencies(test_speech_enroll hmi-enroll hmi-listen)
