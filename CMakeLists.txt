cmake_minimum_required(VERSION 3.20)
project(egotwin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(EGOTWIN_BUILD_TESTS "Build the test suite and the benchmark program" ON)
option(EGOTWIN_PYTHON_MODULE "Build the Python package's core, egotwin._core (replay/python; needs nanobind)" OFF)
option(EGOTWIN_WITH_EGL "Build the EGL/OpenGL renderer (render/renderer.h); off: everything else still builds" ON)
option(EGOTWIN_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (CMakePresets.json: asan)" OFF)
option(EGOTWIN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang), with the sanitizers" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)
# Double-precision Bullet: every translation unit that includes Bullet headers
# must see BT_USE_DOUBLE_PRECISION, which the imported target carries.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
# OpenCV, only the modules named. Debian ships OpenCVConfig.cmake in the
# libopencv-dev metapackage (every module); with the per-module -dev
# packages alone the libraries are found one by one.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d imgcodecs videoio)
if(OpenCV_FOUND)
  add_library(egotwin_opencv INTERFACE)
  target_link_libraries(egotwin_opencv INTERFACE ${OpenCV_LIBS})
  target_include_directories(egotwin_opencv INTERFACE ${OpenCV_INCLUDE_DIRS})
else()
  find_path(EGOTWIN_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  add_library(egotwin_opencv INTERFACE)
  target_include_directories(egotwin_opencv INTERFACE ${EGOTWIN_OPENCV_INCLUDE_DIR})
  foreach(module core imgproc calib3d imgcodecs videoio)
    find_library(EGOTWIN_OPENCV_${module} opencv_${module} REQUIRED)
    target_link_libraries(egotwin_opencv INTERFACE ${EGOTWIN_OPENCV_${module}})
  endforeach()
endif()
find_package(meshoptimizer REQUIRED)
if(EGOTWIN_WITH_EGL)
  # glvnd's libOpenGL (GL without GLX) and libEGL.
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
endif()

# Where the CLI looks for assets/ when EGOTWIN_ASSETS is unset and no
# installed copy sits beside the executable.
set(EGOTWIN_SOURCE_ASSETS "${CMAKE_CURRENT_SOURCE_DIR}/assets")
set(EGOTWIN_INSTALL_ASSETS "${CMAKE_INSTALL_DATADIR}/egotwin/assets")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(EGOTWIN_SANITIZE OR EGOTWIN_FUZZ)
  # UBSan findings stop the program, as ASan's do.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EGOTWIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EGOTWIN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(twin)
add_subdirectory(retarget)
add_subdirectory(render)
add_subdirectory(replay)

if(EGOTWIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EGOTWIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# In a wheel (scikit-build-core), the executable goes to the environment's
# bin/ and the assets to its share/egotwin/assets, where both the CLI and
# the Python package look.
if(SKBUILD)
  install(DIRECTORY assets/ DESTINATION ${SKBUILD_DATA_DIR}/${EGOTWIN_INSTALL_ASSETS})
else()
  install(DIRECTORY assets/ DESTINATION ${EGOTWIN_INSTALL_ASSETS})
endif()

# Writes assets/models/ from the vendor URDFs (docs/models.md); not installed.
add_executable(egotwin-derive-model scripts/derive_model.cc scripts/derived_geometry.cc)
target_link_libraries(egotwin-derive-model PRIVATE egotwin_twin egotwin_render meshoptimizer::meshoptimizer CLI11::CLI11)
add_executable(egotwin-find-hand-poses scripts/find_hand_poses.cc)
target_link_libraries(egotwin-find-hand-poses PRIVATE egotwin_twin CLI11::CLI11)
