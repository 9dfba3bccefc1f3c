# datasets/: the synthetic scene renderer, sample scenes and (later) importers for real data.
add_subdirectory(synth)
