# engine/audio: spatial audio through OpenAL Soft (the engine generates its configuration),
# the game's synthesised sounds, WAV files through libsndfile, the scene's AudioSources.
pkg_check_modules(openal REQUIRED IMPORTED_TARGET openal)
pkg_check_modules(sndfile REQUIRED IMPORTED_TARGET sndfile)
cave_module(audio
  SOURCES
    src/audio_engine.cpp
    src/audio_scene.cpp
    src/sound_file.cpp
    src/sound_synth.cpp
    src/sound_hooks.cpp
  PUBLIC_DEPS cave::scene
  PRIVATE_DEPS PkgConfig::openal PkgConfig::sndfile)
