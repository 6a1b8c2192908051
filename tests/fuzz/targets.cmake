# The fuzz targets (docs/architecture.md, "Fuzzing"): NAME=LIBRARY[,LIBRARY...], each
# tests/fuzz/NAME_fuzz.cpp. tools/fuzz builds them under libFuzzer (build-asan/, clang, the asan preset);
# tests/CMakeLists.txt replays each one's kept corpus and regression inputs through the same
# entry point in every build (ctest fuzz_replay_NAME, label unit).
set(CAVE_FUZZ_TARGETS
  mcap_reader=cave::record
  step_log=cave::record
  wiimote_report=cave::wiimote
  depth_frame=cave::depth
  dtrack=cave::tracker
  natnet=cave::tracker
  vrpn=cave::tracker
  console_request=cave::console
  frame_packet=cave::cluster,PkgConfig::zstd
  scenario=cave::training
  depth_table=cave::depth
  mpcdi=cave::warp
  config_files=cave::display,cave::warp,cave::input,cave::hal,cave::scene,cave::depth,cave::tracker,cave::gpio,cave::kinect,cave::wiimote,cave::records
  gltf=cave::scene
  records=cave::records)
