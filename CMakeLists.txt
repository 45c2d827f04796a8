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

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES stand_in_line_core stand_in_line_sim
)

# Warnings are errors on the project's own targets only.
set(SIL_WARNINGS -Wall -Wextra -Werror)

# --- core: no ROS, no Bullet -------------------------------------------------------------------
file(GLOB SIL_CORE_SOURCES CONFIGURE_DEPENDS
  src/common/*.cpp src/perception/*.cpp src/social/*.cpp src/behavior/*.cpp src/navigation/*.cpp)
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

# --- the CLI ----------------------------------------------------------------------------------
file(GLOB SIL_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
add_executable(sil ${SIL_TOOL_SOURCES})
target_link_libraries(sil PRIVATE stand_in_line_sim)
target_compile_options(sil PRIVATE ${SIL_WARNINGS})

install(TARGETS stand_in_line_core stand_in_line_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS sil RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config data urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# --- benchmarks -------------------------------------------------------------------------------
# The accuracy sweep (bench/detection_accuracy.cpp) needs only the libraries.
add_executable(detection_accuracy bench/detection_accuracy.cpp)
target_link_libraries(detection_accuracy PRIVATE stand_in_line_sim)
target_compile_options(detection_accuracy PRIVATE ${SIL_WARNINGS})
find_package(benchmark QUIET)
find_package(PCL QUIET COMPONENTS common search segmentation kdtree)
if(benchmark_FOUND AND PCL_FOUND)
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
  file(GLOB_RECURSE SIL_TEST_SOURCES CONFIGURE_DEPENDS test/*_test.cpp)
  foreach(src ${SIL_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} stand_in_line_sim gtest_main)
    target_compile_options(${name} PRIVATE ${SIL_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      SIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SIL_BINARY="$<TARGET_FILE:sil>")
    add_dependencies(${name} sil)
  endforeach()
  # The core and the simulator must not include ROS headers (DESIGN.md).
  add_test(NAME no_ros_in_core
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -P
      ${CMAKE_CURRENT_SOURCE_DIR}/test/check_no_ros.cmake)
  # package.xml and the apt list of scripts/deps.sh name the same dependencies.
  add_test(NAME deps_match_package_xml COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/deps.sh --check)
  # Formatting is part of the test suite.
  find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
  if(CLANG_FORMAT)
    add_test(NAME clang_format
      COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_format.cmake)
  endif()
endif()
