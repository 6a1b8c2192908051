# engine/physics_predict: physics prediction after Dupre, Argyriou and Greenhill
# (../shared/seeds/physics-prediction.txt): a particle effect simulated for its first
# samples, the rest of each track predicted by support vector regression (Debian's libsvm,
# a polynomial kernel) learned offline from the effect simulated under a grid of impulses.
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
cave_module(physics_predict
  SOURCES
    src/ballistic.cpp
    src/svr.cpp
    src/trajectory_model.cpp
  PUBLIC_DEPS cave::core
  PRIVATE_DEPS ${LIBSVM_LIBRARY})
target_include_directories(cave_physics_predict PRIVATE ${LIBSVM_INCLUDE_DIR})
