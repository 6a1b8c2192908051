# One test executable per module; sources mirror the module tree.
include(GoogleTest)

# Real third-party data the tests check against (shared/ beside the clone, as in CI).
get_filename_component(CAVE_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)

# Under ASan, LeakSanitizer reports allocations of the Vulkan driver and layers (Mesa,
# dlopen-ed and unloaded at exit, so they cannot be suppressed by name). Tests that load
# a Vulkan driver keep ASan and UBSan but run without leak detection (LOADS_VULKAN); so do
# tests that load OpenNI2's drivers, which leak the same way (LOADS_OPENNI2).
function(cave_test name)
  cmake_parse_arguments(ARG "LOADS_VULKAN;LOADS_OPENNI2" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # A unity build (test files compiled eight at a time) halves the tests' compile time:
  # most of it is GoogleTest's and nlohmann-json's templates, instantiated once per
  # translation unit. So a test file's helpers are its own by name, not only by being in
  # an anonymous namespace; what several share lives in tests/support/. GCC's
  # -Wsubobject-linkage, which the unity build triggers for every fixture in an anonymous
  # namespace (each file is then an "included" file), says nothing about real code here.
  if(CAVE_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
  # The tests' own code at -O1 in an optimised build (a quarter less compile time): the
  # libraries they test, and every program shipped, keep the build type's -O2.
  if(CMAKE_BUILD_TYPE MATCHES "^(RelWithDebInfo|Release)$")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    CAVE_SHARED_DATA_DIR="${CAVE_SHARED_DATA_DIR}"
    CAVE_CONTENT_DIR="${CMAKE_SOURCE_DIR}/content"
    CAVE_RECORDINGS_DIR="${CMAKE_BINARY_DIR}/content/recordings"
    CAVE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  cave_target_settings(${name})
  # The training records a test's sessions add stay in the build, not in the user's home.
  set(properties LABELS "${ARG_LABELS}" ENVIRONMENT_MODIFICATION "XDG_DATA_HOME=set:${CMAKE_BINARY_DIR}/test-output/xdg-data")
  if(CAVE_SANITIZE AND (ARG_LOADS_VULKAN OR ARG_LOADS_OPENNI2))
    list(APPEND properties ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  if("unit" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY CAVE_UNIT_TESTS ${name})
  endif()
endfunction()

cave_test(test_core
  SOURCES engine/core/clock_test.cpp engine/core/rng_test.cpp engine/core/job_system_test.cpp
          engine/core/log_test.cpp engine/core/hash_test.cpp engine/core/config_test.cpp
          engine/core/one_euro_test.cpp engine/core/sha256_test.cpp engine/core/utf8_test.cpp engine/core/base64_test.cpp
  DEPS cave::core LABELS unit)

cave_test(test_ecs
  SOURCES engine/ecs/entity_test.cpp engine/ecs/world_test.cpp engine/ecs/randomized_test.cpp
          engine/ecs/schedule_test.cpp
  DEPS cave::ecs LABELS unit)

cave_test(test_scene
  SOURCES engine/scene/transform_test.cpp engine/scene/gltf_samples_test.cpp engine/scene/gltf_bad_input_test.cpp
          engine/scene/animation_test.cpp engine/scene/scene_loader_test.cpp
  DEPS cave::scene LABELS unit)

cave_test(test_display
  SOURCES engine/display/rig_test.cpp engine/display/mirror_test.cpp engine/display/monitor_outputs_test.cpp
  DEPS cave::display LABELS unit)

cave_test(test_warp
  SOURCES engine/warp/correction_test.cpp engine/warp/mpcdi_test.cpp engine/warp/structured_light_test.cpp
  DEPS cave::warp cave::render LABELS unit)

# Our Gray-code decoding of the virtual rig's photographs against OpenCV's (structured_light).
cave_test(test_structured_light_opencv
  SOURCES game/structured_light_opencv_test.cpp
  DEPS cave::tools OpenCV::structured_light OpenCV::imgproc OpenCV::core LABELS unit)

cave_test(test_cluster
  SOURCES engine/cluster/frame_packet_test.cpp engine/cluster/screen_assignment_test.cpp
  DEPS cave::cluster PkgConfig::zstd LABELS unit)

cave_test(test_audio
  SOURCES engine/audio/sound_synth_test.cpp engine/audio/spatial_mix_test.cpp
  DEPS cave::audio LABELS unit)
target_compile_definitions(test_audio PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>")
add_dependencies(test_audio cave)

cave_test(test_render
  SOURCES engine/render/draw_list_test.cpp engine/render/render_view_test.cpp engine/render/view_culling_test.cpp
          engine/render/stereo_frames_test.cpp
  DEPS cave::render LABELS unit)

# Tests that draw on the Vulkan device (lavapipe without a GPU), validation layers on.
cave_test(test_render_gpu
  SOURCES engine/render/golden_test.cpp engine/render/gpu_geometry_test.cpp engine/render/screen_layer_test.cpp
  DEPS cave::render cave::display cave_shaders LABELS unit LOADS_VULKAN)
target_compile_definitions(test_render_gpu PRIVATE CAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

cave_test(test_physics_gpu
  SOURCES engine/physics_gpu/vulkan_pbd_test.cpp
  DEPS cave::physics_gpu LABELS unit LOADS_VULKAN)

# Dear ImGui's frames through the screen layer, rendered on lavapipe.
cave_test(test_ui
  SOURCES engine/ui/ui_context_test.cpp
  DEPS cave::ui LABELS unit LOADS_VULKAN)

# The window target under a private Xvfb.
cave_test(test_render_window
  SOURCES engine/render/window_test.cpp
  DEPS cave::render glfw LABELS unit LOADS_VULKAN)

# A Vulkan layer that loses the device at the Nth queue submission: the device-lost tests
# run the real program and driver with it in between (tests/support/lose_device_layer).
find_package(Vulkan REQUIRED)
add_library(cave_lose_device_layer MODULE support/lose_device_layer/lose_device_layer.cpp)
target_link_libraries(cave_lose_device_layer PRIVATE Vulkan::Headers)
cave_target_settings(cave_lose_device_layer)
set(CAVE_LOSE_DEVICE_LAYER_DIR "${CMAKE_BINARY_DIR}/lose_device_layer")
file(GENERATE OUTPUT "${CAVE_LOSE_DEVICE_LAYER_DIR}/VkLayer_cave_lose_device.json"
     INPUT "${CMAKE_CURRENT_SOURCE_DIR}/support/lose_device_layer/VkLayer_cave_lose_device.json.in")

cave_test(test_camera_calibration
  SOURCES devices/camera_calibration/intrinsic_calibration_test.cpp
  DEPS cave::camera_calibration LABELS unit)

cave_test(test_game
  SOURCES game/session_test.cpp game/run_plan_test.cpp game/live_replay_test.cpp game/cli_test.cpp game/mirror_plan_test.cpp game/crowd_mesh_test.cpp
          game/synthetic_depth_test.cpp game/avatar_test.cpp game/cli_depth_test.cpp game/cli_trackers_test.cpp game/cli_monitors_test.cpp game/calibrate_projector_test.cpp game/soft_body_scene_test.cpp game/flame_flipbook_test.cpp
  DEPS cave::run cave::records cave::play cave::tools cave::bench cave::options cave::sim_devices cave::visuals cave::session LABELS unit LOADS_VULKAN)
target_compile_definitions(test_game PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>" CAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             CAVE_LOSE_DEVICE_LAYER_DIR="${CAVE_LOSE_DEVICE_LAYER_DIR}")
add_dependencies(test_game cave cave_lose_device_layer textures)

# The training records on real SQLite files; their xAPI export checked by npm's xapi-validation.
cave_test(test_records
  SOURCES game/records_test.cpp game/records_xapi_test.cpp
  DEPS cave::records PkgConfig::sqlite3 LABELS unit)
target_compile_definitions(test_records PRIVATE CAVE_XAPI_CHECK_DIR="${CMAKE_SOURCE_DIR}/tools/xapi-check")

# The instructor's console over real HTTP (cpp-httplib's client), tried as an attacker would.
cave_test(test_console
  SOURCES game/console_test.cpp
  DEPS cave::console PkgConfig::httplib LABELS unit)

# The training game end to end: the bundled scenario recordings replayed headless.
cave_test(test_training_session
  SOURCES game/training_session_test.cpp game/cli_training_test.cpp game/cli_records_test.cpp game/cli_console_test.cpp game/cli_export_test.cpp game/mcap_cut_test.cpp
          game/desktop_play_test.cpp game/desktop_loop_test.cpp game/prediction_outcome_test.cpp game/third_person_test.cpp
          game/ladder_tutorial_session_test.cpp game/water_supply_session_test.cpp
  DEPS cave::run cave::records cave::play cave::desktop cave::tools cave::bench cave::options cave::sim_devices cave::visuals cave::session
       PkgConfig::httplib LABELS e2e LOADS_VULKAN)
target_compile_definitions(test_training_session PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>" CAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                         CAVE_MCAP_CHECK_DIR="${CMAKE_SOURCE_DIR}/tools/mcap-check")
add_dependencies(test_training_session cave scenario_recordings demo_recording prediction_models)

# cave debrief: recordings replayed from snapshots, their frames against cave run's, the
# page in a real browser, the API as an attacker sees it; and the replay's messages.
cave_test(test_debrief
  SOURCES game/debrief_link_test.cpp game/cli_debrief_test.cpp
  DEPS cave::debrief cave::records cave::core PkgConfig::httplib LABELS e2e LOADS_VULKAN)
target_compile_definitions(test_debrief PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>" CAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_debrief cave scenario_recordings)

# The render cluster under mpirun on this machine (docs/cluster.md).
cave_test(test_cluster_session
  SOURCES game/cluster_test.cpp
  DEPS cave::run cave::play cave::tools cave::bench cave::options cave::sim_devices cave::visuals cave::session LABELS e2e)
target_compile_definitions(test_cluster_session PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>")
add_dependencies(test_cluster_session cave scenario_recordings)

# The sources stay formatted as .clang-format says (tools/format applies it).
add_test(NAME clang_format COMMAND ${CMAKE_SOURCE_DIR}/tools/format --check)
set_tests_properties(clang_format PROPERTIES LABELS style)

# Benchmarks are programs, never timed assertions; the smoke test only checks they run.
add_executable(bench_ecs bench/ecs_bench.cpp)
target_link_libraries(bench_ecs PRIVATE cave::ecs benchmark::benchmark)
cave_target_settings(bench_ecs)
add_test(NAME bench_ecs_smoke COMMAND bench_ecs --benchmark_filter=/1000$ --benchmark_min_time=0.001)
set_tests_properties(bench_ecs_smoke PROPERTIES LABELS bench)

add_test(NAME bench_render_smoke COMMAND cave bench render --frames 1 --runs 1 --case single_view_100k)
set_tests_properties(bench_render_smoke PROPERTIES LABELS bench)
add_test(NAME bench_record_smoke COMMAND cave bench record --seconds 1 --runs 1 --no-sync
         --depth-frames ${CAVE_SHARED_DATA_DIR}/depth/skeltrack --out ${CMAKE_BINARY_DIR}/test-output/bench_record)
set_tests_properties(bench_record_smoke PROPERTIES LABELS bench)
add_test(NAME bench_pbd_smoke COMMAND cave bench pbd --frames 2)
set_tests_properties(bench_pbd_smoke PROPERTIES LABELS bench)
add_test(NAME bench_crowd_smoke COMMAND cave bench crowd --agents 1000 --threads 1,2 --runs 1 --steps 5)
set_tests_properties(bench_crowd_smoke PROPERTIES LABELS bench)
add_test(NAME bench_smoke_smoke COMMAND cave bench smoke --seconds 5 --runs 1)
set_tests_properties(bench_smoke_smoke PROPERTIES LABELS bench)
# The prediction paper's evaluation on the build's trained models (its errors are the
# unit test's to check; this runs the command as a user would).
foreach(effect stream flare)
  add_test(NAME predict_check_${effect} COMMAND cave predict-check --effect ${effect} --runs 1
           --json ${CMAKE_BINARY_DIR}/test-output/predict-check-${effect}.json)
  set_tests_properties(predict_check_${effect} PROPERTIES LABELS bench)
endforeach()

cave_test(test_physics
  SOURCES engine/physics/pbd_test.cpp
  DEPS cave::physics LABELS unit)

# Physics prediction (the SVR paper): trained on a grid of impulses, tested on other events.
cave_test(test_physics_predict
  SOURCES engine/physics_predict/trajectory_model_test.cpp
  DEPS cave::physics_predict LABELS unit)

cave_test(test_input
  SOURCES engine/input/action_map_test.cpp engine/input/binding_names_test.cpp
  DEPS cave::input LABELS unit)

cave_test(test_glfw_input
  SOURCES devices/glfw/glfw_devices_test.cpp
  DEPS cave::glfw_input cave::input glfw LABELS unit)

cave_test(test_tracker
  SOURCES devices/tracker/dtrack_test.cpp devices/tracker/natnet_test.cpp devices/tracker/vrpn_test.cpp
  DEPS cave::tracker LABELS unit)

cave_test(test_hal
  SOURCES engine/hal/hal_test.cpp engine/hal/lens_model_test.cpp
  DEPS cave::hal LABELS unit)

cave_test(test_record
  SOURCES devices/record/mcap_test.cpp devices/record/mcap_official_reader_test.cpp devices/record/record_replay_test.cpp
          devices/record/step_log_test.cpp devices/record/mcap_rewrite_test.cpp
          devices/record/ring_recorder_test.cpp
  DEPS cave::record LABELS unit)
target_compile_definitions(test_record PRIVATE CAVE_MCAP_CHECK_DIR="${CMAKE_SOURCE_DIR}/tools/mcap-check")

cave_test(test_wiimote
  SOURCES devices/wiimote/protocol_test.cpp devices/wiimote/calibration_test.cpp devices/wiimote/aim_test.cpp
          devices/wiimote/driver_test.cpp
  DEPS cave::wiimote LABELS unit)

cave_test(test_gpio
  SOURCES devices/gpio/debounce_test.cpp devices/gpio/gpio_config_test.cpp devices/gpio/gpio_device_test.cpp
  DEPS cave::gpio LABELS unit)


# The fire's dynamics: plume, design fires, vent flows, the two-zone model, tenability.
cave_test(test_fire_dynamics
  SOURCES game/fire_dynamics/plume_heat_release_test.cpp game/fire_dynamics/vent_flow_test.cpp
          game/fire_dynamics/zone_model_test.cpp game/fire_dynamics/tenability_test.cpp
  DEPS cave::fire_dynamics LABELS unit)

# The zone model against NFPA 92's smoke-filling correlations over a sweep of rooms and fires.
cave_test(test_fire_validation
  SOURCES game/fire_dynamics/nfpa92_validation_test.cpp
  DEPS cave::fire_dynamics LABELS statistics)

cave_test(test_training
  SOURCES game/training/fire_field_test.cpp game/training/extinguisher_test.cpp game/training/pass_detector_test.cpp
          game/training/building_test.cpp game/training/building_smoke_test.cpp game/training/kitchen_test.cpp game/training/ladder_tutorial_test.cpp
          game/training/hose_hydraulics_test.cpp game/training/water_supply_test.cpp
          game/training/laid_hose_test.cpp game/training/water_supply_scene_test.cpp
  DEPS cave::training LABELS unit)

# Physics prediction inside the game's particle effects, on the build's trained models.
cave_test(test_particle_prediction
  SOURCES game/training/particle_prediction_test.cpp
  DEPS cave::training LABELS unit)
target_compile_definitions(test_particle_prediction PRIVATE CAVE_PREDICTION_DIR="${CMAKE_BINARY_DIR}/content/models/prediction")
add_dependencies(test_particle_prediction prediction_models)

cave_test(test_crowd
  SOURCES engine/crowd/contagion_rules_test.cpp engine/crowd/navigation_test.cpp engine/crowd/avoidance_test.cpp
          engine/crowd/fear_test.cpp engine/crowd/pre_movement_test.cpp engine/crowd/body_size_test.cpp engine/crowd/exit_choice_test.cpp engine/crowd/stairs_test.cpp
          engine/crowd/wall_grid_test.cpp
  DEPS cave::crowd LABELS unit)

# The crowd's verification and validation suite (content/crowd/vv, `cave crowd-vv`): its
# case files and measures, and the whole suite (about a minute) in the release pass.
cave_test(test_crowd_vv
  SOURCES game/crowd_vv_test.cpp
  DEPS cave::crowd_vv LABELS e2e)
target_compile_definitions(test_crowd_vv PRIVATE CAVE_BINARY="$<TARGET_FILE:cave>")
add_dependencies(test_crowd_vv cave)

# The contagion model's statistical tests (hundreds of seeded runs): every ./tools/test,
# but not again under the sanitizers, where they take minutes (the code they run is
# covered there by test_crowd).
cave_test(test_crowd_statistics
  SOURCES engine/crowd/contagion_model_test.cpp
  DEPS cave::crowd LABELS statistics)

cave_test(test_depth
  SOURCES devices/depth/pixel_formats_test.cpp devices/depth/head_detector_test.cpp devices/depth/head_tracker_test.cpp
          devices/depth/correction_table_test.cpp devices/depth/multi_camera_test.cpp devices/depth/skeleton_tracker_test.cpp
          devices/depth/skeleton_filter_test.cpp
  DEPS cave::depth LABELS unit)

# The live camera backends (V4L2, OpenNI2) on a machine without cameras.
cave_test(test_depth_capture
  SOURCES devices/depth/capture_test.cpp
  DEPS cave::depth LABELS unit LOADS_OPENNI2)

# The head tracker against the synthetic camera's rendered sequences: seconds of lavapipe
# rendering per sequence, so not run again under the sanitizers (label statistics).
cave_test(test_depth_tracking
  SOURCES game/depth_tracking_test.cpp
  DEPS cave::run cave::play cave::tools cave::bench cave::options cave::sim_devices cave::visuals cave::session LABELS statistics LOADS_VULKAN)

cave_test(test_kinect
  SOURCES devices/kinect/usb_plan_test.cpp
  DEPS cave::kinect LABELS unit)
target_compile_definitions(test_kinect PRIVATE CAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

cave_test(test_fuzz_mutators
  SOURCES fuzz/mutator_test.cpp
  DEPS cave::record nlohmann_json::nlohmann_json LABELS unit)

# Every fuzz target's kept corpus and regression inputs, replayed through its entry point
# (tests/fuzz/replay_main.cpp instead of libFuzzer's): a crash found once stays found.
include(${CMAKE_SOURCE_DIR}/tests/fuzz/targets.cmake)
foreach(entry ${CAVE_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${entry})
  list(POP_FRONT parts name)
  string(REPLACE "," ";" parts ${parts})
  add_executable(replay_${name} fuzz/${name}_fuzz.cpp fuzz/replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${parts})
  cave_target_settings(replay_${name})
  add_test(NAME fuzz_replay_${name} COMMAND replay_${name} ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${name}
                                                          ${CMAKE_SOURCE_DIR}/tests/fuzz/regressions/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit)
  set_property(GLOBAL APPEND PROPERTY CAVE_UNIT_TESTS replay_${name})
endforeach()

# The unit tests' programs and what they run (the cave program, the device-lost layer), and
# nothing else: the sanitizer pass of .ci/run builds this instead of everything (no
# benchmarks, no statistical or end-to-end tests, no generated recordings).
get_property(unit_test_programs GLOBAL PROPERTY CAVE_UNIT_TESTS)
add_custom_target(unit_tests DEPENDS ${unit_test_programs} cave cave_lose_device_layer)
