# game/tools: the installer's, designer's and researcher's commands -- depth and camera
# calibration, the head tracker's tools, USB planning, the Kinect's motor, content
# generation (models, sounds, the prediction models), the mirror display study, crowd runs,
# the crowd's verification and validation suite, the smoke model's room, the physics
# prediction's evaluation, the projectors' correction seen on a test pattern.
cave_module(tools
  SOURCES
    src/cmd_audio.cpp
    src/cmd_calibrate_depth.cpp
    src/cmd_calibrate_intrinsics.cpp
    src/cmd_crowd_sim.cpp
    src/cmd_crowd_vv.cpp
    src/cmd_depth_head.cpp
    src/cmd_depth_skeleton.cpp
    src/depth_frame_file.cpp
    src/cmd_depth_sim.cpp
    src/cmd_fire_sim.cpp
    src/cmd_kinect_motor.cpp
    src/cmd_make_models.cpp
    src/cmd_make_textures.cpp
    src/cmd_mirror_plan.cpp
    src/cmd_prediction.cpp
    src/cmd_usb_plan.cpp
    src/cmd_wiimote_decode.cpp
    src/cmd_warp_check.cpp
    src/cmd_calibrate_projector.cpp
    src/projector_calibration.cpp
    src/projector_rig.cpp
    src/mirror_plan.cpp
  PUBLIC_DEPS cave::display cave::warp
  PRIVATE_DEPS cave::options cave::session cave::sim_devices cave::visuals cave::audio cave::camera_calibration cave::crowd cave::crowd_vv cave::fire_dynamics cave::depth cave::kinect cave::wiimote cave::render cave::training cave::physics_predict
)
