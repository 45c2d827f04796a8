cmake_minimum_required(VERSION 3.16)
# C is enabled because Debian's VTK (pulled in by PCL's config) needs MPI::MPI_C.
project(stand_in_line LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ROS 1 from Debian 12's packages. Only stand_in_line_ros and the nodes use these; the core and
# the simulator link none of them (the ctest no_ros_in_core checks their sources).
set(SIL_ROS_COMPONENTS
  roscpp std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs diagnostic_msgs
  actionlib actionlib_msgs move_base_msgs message_filters tf2_ros tf2_geometry_msgs rosbag cv_bridge
  dynamic_reconfigure std_srvs stereo_msgs image_transport diagnostic_updater)
find_package(catkin REQUIRED COMPONENTS ${SIL_ROS_COMPONENTS})
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)

# --- ROS interfaces: messages and actions, dynamic_reconfigure (all before catkin_package) -----
# The messages and actions are a package of their own, stand_in_line_msgs/ (REP-144), which a
# consumer can take alone. A catkin workspace that holds it as a package configures it first
# (package.xml depends on it; its targets exist then); otherwise, or unless
# SIL_USE_INSTALLED_MSGS says it is installed, it is built here, into the same devel space.
option(SIL_USE_INSTALLED_MSGS "Use an installed stand_in_line_msgs instead of ./stand_in_line_msgs" OFF)
if(NOT TARGET stand_in_line_msgs_generate_messages AND NOT SIL_USE_INSTALLED_MSGS)
  # A subproject on purpose (catkin_lint's "subproject"): built as a workspace would build it, in
  # its own directory scope with its own project().
  #catkin_lint: ignore subproject
  add_subdirectory(stand_in_line_msgs)
  # roslib (rostopic echo, rosbag) looks packages up by ROS_PACKAGE_PATH, which does not look
  # inside this package's folder: devel/setup.bash adds stand_in_line_msgs/ to it.
  set(SIL_MSGS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/stand_in_line_msgs)
  catkin_add_env_hooks(50.stand_in_line_msgs SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)
endif()
find_package(stand_in_line_msgs REQUIRED)
generate_dynamic_reconfigure_options(cfg/StereoVision.cfg cfg/Navigation.cfg cfg/BaseControl.cfg
  cfg/LineModel.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES stand_in_line_core stand_in_line_sim stand_in_line_speech stand_in_line_ros
    stand_in_line_sim_ros
  CATKIN_DEPENDS stand_in_line_msgs ${SIL_ROS_COMPONENTS}
)

# catkin_lint (a ctest below): the scripts in scripts/ are developer tools, not installed; the
# libraries export the include paths of Debian's OpenCV, Bullet, urdfdom and ROS, which
# catkin_package's CATKIN_DEPENDS and the system's packages provide to users.
#catkin_lint: ignore uninstalled_script external_interface_path

# Warnings are errors on the project's own targets only.
set(SIL_WARNINGS -Wall -Wextra -Werror)

# Sanitized and fuzzing builds (scripts/sanitize.sh, scripts/fuzz.sh; a build dir of their own).
# SIL_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on everything built here, any
# finding fatal. SIL_FUZZ (clang only): also coverage for libFuzzer, and the targets in fuzz/.
option(SIL_SANITIZE "Build with ASan + UBSan" OFF)
option(SIL_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies SIL_SANITIZE)" OFF)
if(SIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SIL_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  set(SIL_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SIL_SANITIZE)
  set(SIL_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    list(APPEND SIL_SANITIZERS -gline-tables-only)
  else()
    list(APPEND SIL_SANITIZERS -g1)
    # GCC's instrumentation makes -Wmaybe-uninitialized fire inside libstdc++ (std::regex's
    # std::function state at -O3), which -Werror turns into a failed build; GCC documents the
    # sanitizers' false positives. The ordinary build keeps the warning.
    list(APPEND SIL_WARNINGS -Wno-maybe-uninitialized)
  endif()
  add_compile_options(${SIL_SANITIZERS} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- core: no ROS, no Bullet -------------------------------------------------------------------
file(GLOB SIL_CORE_SOURCES CONFIGURE_DEPENDS
  src/common/*.cpp src/perception/*.cpp src/social/*.cpp src/behavior/*.cpp src/navigation/*.cpp
  src/control/*.cpp src/robot/*.cpp)
add_library(stand_in_line_core ${SIL_CORE_SOURCES})
target_include_directories(stand_in_line_core PUBLIC include)
target_link_libraries(stand_in_line_core PUBLIC
  Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(stand_in_line_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(stand_in_line_core PRIVATE ${SIL_WARNINGS})

# --- sim: Bullet + core, no ROS -----------------------------------------------------------------
file(GLOB SIL_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
add_library(stand_in_line_sim ${SIL_SIM_SOURCES})
target_include_directories(stand_in_line_sim PUBLIC include)
target_include_directories(stand_in_line_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(stand_in_line_sim PUBLIC stand_in_line_core ${BULLET_LIBRARIES} urdfdom::urdfdom_model)
target_compile_options(stand_in_line_sim PRIVATE ${SIL_WARNINGS})

# --- speech: espeak-ng synthesis to WAV files, no ROS ------------------------------------------
find_path(ESPEAK_NG_INCLUDE_DIR espeak-ng/speak_lib.h REQUIRED)
find_library(ESPEAK_NG_LIBRARY espeak-ng REQUIRED)
file(GLOB SIL_SPEECH_SOURCES CONFIGURE_DEPENDS src/speech/*.cpp)
add_library(stand_in_line_speech ${SIL_SPEECH_SOURCES})
target_include_directories(stand_in_line_speech PUBLIC include)
target_include_directories(stand_in_line_speech SYSTEM PRIVATE ${ESPEAK_NG_INCLUDE_DIR})
target_link_libraries(stand_in_line_speech PRIVATE ${ESPEAK_NG_LIBRARY})
target_compile_options(stand_in_line_speech PRIVATE ${SIL_WARNINGS})

# --- ROS: the shared node helper and the conversions (src/ros), then one node per nodes/*.cpp ---
# The robot's nodes link the core and speech only: on a real robot there is no simulator.
file(GLOB SIL_ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(stand_in_line_ros ${SIL_ROS_SOURCES})
target_include_directories(stand_in_line_ros PUBLIC include)
target_include_directories(stand_in_line_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
  ${stand_in_line_msgs_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
# urdfdom: pan_tilt reads its joint limits from robot_description.
target_link_libraries(stand_in_line_ros PUBLIC
  stand_in_line_core stand_in_line_speech ${catkin_LIBRARIES} urdfdom::urdfdom_model)
target_compile_options(stand_in_line_ros PRIVATE ${SIL_WARNINGS})
# Generated message, action and dynamic_reconfigure headers come first.
add_dependencies(stand_in_line_ros ${PROJECT_NAME}_gencfg ${stand_in_line_msgs_EXPORTED_TARGETS}
  ${catkin_EXPORTED_TARGETS})
# The simulator's node (src/sim_ros): the ROS layer over the simulator.
file(GLOB SIL_SIM_ROS_SOURCES CONFIGURE_DEPENDS src/sim_ros/*.cpp)
add_library(stand_in_line_sim_ros ${SIL_SIM_ROS_SOURCES})
target_link_libraries(stand_in_line_sim_ros PUBLIC stand_in_line_ros stand_in_line_sim)
target_compile_options(stand_in_line_sim_ros PRIVATE ${SIL_WARNINGS})

# nodes/<name>.cpp is the node <name> (rosrun stand_in_line <name>); its target is
# sil_<name>_node so that a node may share a name with the package or another target. A main is
# init -> options -> construct -> spin through stand_in_line_ros::RunNode
# (include/stand_in_line/ros/node.h). Only the simulator's node and order_coffee (whose default
# place is a scenario's order place) link the simulator.
set(SIL_SIM_NODES sim order_coffee)
file(GLOB SIL_NODE_SOURCES CONFIGURE_DEPENDS nodes/*.cpp)
set(SIL_NODE_TARGETS "")
foreach(src ${SIL_NODE_SOURCES})
  get_filename_component(node ${src} NAME_WE)
  add_executable(sil_${node}_node ${src})
  set_target_properties(sil_${node}_node PROPERTIES OUTPUT_NAME ${node})
  if(node IN_LIST SIL_SIM_NODES)
    target_link_libraries(sil_${node}_node PRIVATE stand_in_line_sim_ros)
  else()
    target_link_libraries(sil_${node}_node PRIVATE stand_in_line_ros)
  endif()
  target_compile_options(sil_${node}_node PRIVATE ${SIL_WARNINGS})
  list(APPEND SIL_NODE_TARGETS sil_${node}_node)
endforeach()

# --- the CLI ----------------------------------------------------------------------------------
file(GLOB SIL_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
add_executable(sil ${SIL_TOOL_SOURCES})
target_link_libraries(sil PRIVATE stand_in_line_sim)
target_compile_options(sil PRIVATE ${SIL_WARNINGS})

install(TARGETS stand_in_line_core stand_in_line_sim stand_in_line_speech stand_in_line_ros
  stand_in_line_sim_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS sil ${SIL_NODE_TARGETS} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config data launch urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# --- fuzz targets: fuzz/<name>_fuzz.cpp, seeds in fuzz/corpus/<name>/ (scripts/fuzz.sh) -------
if(SIL_FUZZ)
  file(GLOB SIL_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  foreach(src ${SIL_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE stand_in_line_sim)
    target_compile_options(${name} PRIVATE ${SIL_WARNINGS})
    target_compile_definitions(${name} PRIVATE SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
elseif(CATKIN_ENABLE_TESTING)
  # Without libFuzzer (the ordinary build): each target with fuzz/replay_main.cpp, run by ctest
  # over its seed corpus, so that the targets keep compiling and every kept input is replayed.
  file(GLOB SIL_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  foreach(src ${SIL_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name}_replay ${src} fuzz/replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE stand_in_line_sim)
    target_compile_options(${name}_replay PRIVATE ${SIL_WARNINGS})
    target_compile_definitions(${name}_replay PRIVATE SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    string(REGEX REPLACE "_fuzz$" "" corpus ${name})
    add_test(NAME ${name}_replay
      COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${corpus})
    set_tests_properties(${name}_replay PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# --- benchmarks -------------------------------------------------------------------------------
# The accuracy sweep (bench/detection_accuracy.cpp) needs only the libraries.
add_executable(detection_accuracy bench/detection_accuracy.cpp)
target_link_libraries(detection_accuracy PRIVATE stand_in_line_sim)
target_compile_options(detection_accuracy PRIVATE ${SIL_WARNINGS})
install(TARGETS detection_accuracy RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Google Benchmark and PCL are test dependencies (package.xml): only with testing on.
if(CATKIN_ENABLE_TESTING)
  find_package(benchmark QUIET)
  find_package(PCL QUIET COMPONENTS common search segmentation kdtree)
endif()
if(CATKIN_ENABLE_TESTING AND benchmark_FOUND AND PCL_FOUND)
  file(GLOB SIL_BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
  foreach(src ${SIL_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE ${PCL_DEFINITIONS}
      SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(${name} PRIVATE stand_in_line_sim benchmark::benchmark ${PCL_LIBRARIES})
  endforeach()
endif()

# --- tests: one gtest per unit, test/<area>/<unit>_test.cpp -----------------------------------
if(CATKIN_ENABLE_TESTING)
  # Tests under test/ros/ link the ROS layer; every other gtest links no ROS library.
  file(GLOB_RECURSE SIL_TEST_SOURCES CONFIGURE_DEPENDS test/*_test.cpp)
  foreach(src ${SIL_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} stand_in_line_sim stand_in_line_speech gtest_main)
    if(src MATCHES "/test/ros/")
      target_link_libraries(${name} stand_in_line_sim_ros)
    endif()
    target_compile_options(${name} PRIVATE ${SIL_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SIL_BINARY="$<TARGET_FILE:sil>")
    add_dependencies(${name} sil)
  endforeach()
  # Node-interface tests (test/ros/*.test): each .test file runs the nodes it names and one
  # gtest node, test/ros/<name>_rostest.cpp, built as the executable <name>_rostest.
  find_package(rostest REQUIRED)
  file(GLOB SIL_ROSTEST_SOURCES CONFIGURE_DEPENDS test/ros/*_rostest.cpp)
  foreach(src ${SIL_ROSTEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src})
    target_link_libraries(${name} stand_in_line_sim_ros ${GTEST_LIBRARIES} gtest_main)
    target_compile_options(${name} PRIVATE ${SIL_WARNINGS})
    target_compile_definitions(${name} PRIVATE SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(tests ${name} ${SIL_NODE_TARGETS})
  endforeach()
  file(GLOB SIL_ROSTEST_FILES CONFIGURE_DEPENDS test/ros/*.test)
  foreach(test_file ${SIL_ROSTEST_FILES})
    add_rostest(${test_file})
  endforeach()
  # Every launch file parses and names only nodes and arguments that exist.
  find_package(roslaunch REQUIRED)
  file(GLOB_RECURSE SIL_LAUNCH_FILES CONFIGURE_DEPENDS launch/*.launch)
  foreach(launch_file ${SIL_LAUNCH_FILES})
    roslaunch_add_file_check(${launch_file})
  endforeach()
  # Every launch argument has doc= and a default (roslaunch --ros-args).
  add_test(NAME launch_args_documented
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/launch_args.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # The coffee-run wrapper ends when the sim dies at start-up (roslaunch alone hangs).
  add_test(NAME coffee_run_bad_scenario
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/coffee_run_bad_scenario.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # A scenario outside the package (sil scenario generate --out DIR) runs in sim.launch.
  add_test(NAME sim_outside_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_outside_package.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:sil>)
  set_tests_properties(sim_outside_package PROPERTIES TIMEOUT 300)
  # Sharded batches of `sil trials`: the Slurm job array on a one-node Slurm the test starts and
  # stops (munge, slurmctld, slurmd on localhost), and the GNU parallel driver on this host.
  add_test(NAME trials_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/trials_slurm.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:sil>)
  add_test(NAME trials_parallel
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/trials_parallel.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:sil>)
  set_tests_properties(trials_slurm trials_parallel PROPERTIES TIMEOUT 600)
  # ROS on the loopback by default (scripts/ros_env.sh): the master binds 127.0.0.1 only.
  add_test(NAME ros_loopback
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros_loopback.sh
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # The messages' package builds alone, as a consumer takes it.
  add_test(NAME msgs_standalone
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/msgs_standalone.sh ${CMAKE_CURRENT_SOURCE_DIR})
  # catkin_lint: package.xml and this file agree (no errors, no warnings).
  find_program(CATKIN_LINT catkin_lint)
  if(CATKIN_LINT)
    add_test(NAME catkin_lint COMMAND ${CATKIN_LINT} -W1 --strict ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/stand_in_line_msgs)
  endif()
  # The core and the simulator must not include ROS headers (doc/ARCHITECTURE.md).
  add_test(NAME no_ros_in_core
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -P
      ${CMAKE_CURRENT_SOURCE_DIR}/test/check_no_ros.cmake)
  # Every include points down the layers (common <- ... <- robot <- sim, ros).
  add_test(NAME layers
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -P
      ${CMAKE_CURRENT_SOURCE_DIR}/test/check_layers.cmake)
  # package.xml and the apt list of scripts/deps.sh name the same dependencies.
  add_test(NAME deps_match_package_xml COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/deps.sh --check)
  # clang-tidy (.clang-tidy) over every source is part of the test suite.
  find_program(CLANG_TIDY NAMES clang-tidy clang-tidy-14)
  if(CLANG_TIDY)
    add_test(NAME clang_tidy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/tidy.sh
      ${CMAKE_BINARY_DIR})
    set_tests_properties(clang_tidy PROPERTIES TIMEOUT 3000)
  endif()
  # Formatting is part of the test suite.
  find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
  if(CLANG_FORMAT)
    add_test(NAME clang_format
      COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_format.cmake)
  endif()
endif()

# Every test's ROS (the rostests' masters and nodes) on the loopback, however ctest is run; see
# scripts/ros_env.sh.
if(CATKIN_ENABLE_TESTING)
  get_property(SIL_ALL_TESTS DIRECTORY PROPERTY TESTS)
  set_tests_properties(${SIL_ALL_TESTS} PROPERTIES ENVIRONMENT "ROS_IP=127.0.0.1")
endif()
