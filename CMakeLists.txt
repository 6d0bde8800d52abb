cmake_minimum_required(VERSION 3.16)
project(acslam CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(ACSLAM_WERROR "Treat warnings in project code as errors" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer for every target of the package (scripts/acslam
# test --sanitize builds this in its own workspace); any UB report aborts.
option(ACSLAM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ACSLAM_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings in std::function/std::regex under ASan
  # -g1: line tables are all a sanitizer report needs, and they build much faster than -g;
  # -O1, as the ASan documentation advises: faster to build, the reports keep their frames
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized -g1 -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp roslib pluginlib tf2 tf2_ros std_msgs geometry_msgs nav_msgs visualization_msgs sensor_msgs rosgraph_msgs
  tf2_msgs message_generation actionlib actionlib_msgs move_base_msgs)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)  # Debian's ompl.pc is broken (-std=c++14, a NOTFOUND path): use the CMake config
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED tinyxml2)
pkg_check_modules(ODE REQUIRED ode)  # ODE has no CMake config; Debian builds it in double precision

# messages and actions of the distributed nodes (msg/, action/)
add_message_files(DIRECTORY msg FILES FrontierPoint.msg FrontierArray.msg SlamStatus.msg AgentStatus.msg SlamGraphNode.msg
                  SlamGraphEdge.msg SlamGraph.msg ScoredFrontier.msg GoalRecord.msg)
add_action_files(DIRECTORY action FILES MergePoints.action ChooseGoals.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS core/include plugins/include ros/include sim_ode/include experiment/include
  LIBRARIES acslam_core acslam_plugin_algorithms acslam_ros acslam_ros_nodes acslam_sim acslam_experiment
  CATKIN_DEPENDS roscpp pluginlib tf2 tf2_ros std_msgs geometry_msgs nav_msgs visualization_msgs sensor_msgs
                 rosgraph_msgs tf2_msgs message_runtime actionlib actionlib_msgs move_base_msgs)

set(ACSLAM_WARNINGS -Wall -Wextra)
if(ACSLAM_WERROR)
  list(APPEND ACSLAM_WARNINGS -Werror)
endif()

# Third-party headers are SYSTEM so that -Wall -Wextra applies to project code only.
include_directories(core/include plugins/include ros/include sim_ode/include experiment/include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR}
                    ${YAML_CPP_INCLUDE_DIR} ${TINYXML2_INCLUDE_DIRS} ${ODE_INCLUDE_DIRS}
                    ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})

# --- core: plain C++, no ROS ---------------------------------------------------------------
add_library(acslam_core
  core/src/config.cpp
  core/src/mapping/grid_merge.cpp
  core/src/metrics/coverage.cpp
  core/src/metrics/map_quality.cpp
  core/src/metrics/oracle.cpp
  core/src/metrics/trajectory_error.cpp
  core/src/mapping/octo_mapper.cpp
  core/src/slam/agent_slam.cpp
  core/src/slam/orb_features.cpp
  core/src/slam/pose_estimation.cpp
  core/src/slam/pose_graph.cpp
  core/src/slam/block_cholesky.cpp
  core/src/slam/rgbd_frame.cpp
  core/src/slam/tracker.cpp
  core/src/slam/depth_icp.cpp
  core/src/slam/uncertainty.cpp
  core/src/exploration/assignment.cpp
  core/src/exploration/executor.cpp
  core/src/exploration/goal_server.cpp
  core/src/exploration/map_measures.cpp
  core/src/exploration/laser_layer.cpp
  core/src/slam/svd3.cpp
  core/src/exploration/path_follower.cpp
  core/src/frontier_pipeline.cpp
  core/src/fs_utils.cpp
  core/src/frontier_utils.cpp
  core/src/grid_map.cpp
  core/src/map_io.cpp
  core/src/memory_tuning.cpp
  core/src/clearance.cpp
  core/src/map_tools.cpp
  core/src/parameters.cpp
  core/src/plugin.cpp
  core/src/plugin_catalog.cpp
  core/src/report.cpp)
target_compile_options(acslam_core PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_core ${OpenCV_LIBS} yaml-cpp ${TINYXML2_LIBRARIES} ${OCTOMAP_LIBRARIES})

# --- sim_ode: the ODE world simulator, plain C++ ----------------------------------------------
add_library(acslam_sim
  sim_ode/src/gaussian_blur.cpp
  sim_ode/src/geometry.cpp
  sim_ode/src/physics.cpp
  sim_ode/src/renderer.cpp
  sim_ode/src/simulator.cpp
  sim_ode/src/visualize.cpp
  sim_ode/src/world.cpp
  sim_ode/src/world_generator.cpp)
target_compile_options(acslam_sim PRIVATE ${ACSLAM_WARNINGS})
# The renderer floors two texture coordinates per pixel: with SSE4.1 (every x86-64 CPU since
# 2008) that is one roundsd instead of a convert-compare-subtract; the images are identical.
# OrbFeatures must round its floats as OpenCV's ORB does: no fused multiply-adds. Its FAST rows
# also come as AVX2 code (one file built with -mavx2, called where the CPU has AVX2).
set_source_files_properties(core/src/slam/orb_features.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(acslam_core PRIVATE core/src/slam/fast_rows_avx2.cpp core/src/slam/svd3_avx2.cpp)
  set_source_files_properties(core/src/slam/fast_rows_avx2.cpp core/src/slam/svd3_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  set_source_files_properties(core/src/slam/svd3.cpp PROPERTIES COMPILE_DEFINITIONS ACSLAM_HAVE_SVD3_AVX2)
  set_source_files_properties(core/src/slam/orb_features.cpp PROPERTIES COMPILE_DEFINITIONS ACSLAM_FAST_AVX2)
endif()
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -msse4.1)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"sse4.1\") ? 0 : 1; }" ACSLAM_HAVE_SSE41)
  unset(CMAKE_REQUIRED_FLAGS)
  if(ACSLAM_HAVE_SSE41)
    set_source_files_properties(sim_ode/src/renderer.cpp PROPERTIES COMPILE_OPTIONS -msse4.1)
  endif()
endif()
target_link_libraries(acslam_sim acslam_core ${ODE_LIBRARIES} ${OpenCV_LIBS})

add_executable(acslam_sim_cli tools/sim_main.cpp)
target_compile_options(acslam_sim_cli PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_sim_cli acslam_experiment acslam_sim)

# --- plugins: algorithms in one plain library, pluginlib registration in thin glue libraries
# (one per interface; names must match plugin_descriptions/*.xml) -----------------------------
add_library(acslam_plugin_algorithms
  plugins/frontier_detectors/opencv_frontier_detector.cpp
  plugins/frontier_detectors/wavefront_frontier_detector.cpp
  plugins/frontier_detectors/rrt_frontier_detector.cpp
  plugins/frontier_filters/basic_filters.cpp
  plugins/frontier_filters/exploration_filters.cpp
  plugins/utilities/utilities.cpp
  plugins/utilities/spanning_tree_utility.cpp
  plugins/allocators/allocators.cpp
  plugins/relocalization/relocalization.cpp
  plugins/planners/ompl_planner.cpp)
target_compile_options(acslam_plugin_algorithms PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_plugin_algorithms acslam_core ${OMPL_LIBRARIES})

add_library(acslam_frontier_detectors plugins/glue/frontier_detectors_export.cpp)
add_library(acslam_frontier_filters plugins/glue/frontier_filters_export.cpp)
add_library(acslam_utility_functions plugins/glue/utility_functions_export.cpp)
add_library(acslam_goal_allocators plugins/glue/goal_allocators_export.cpp)
add_library(acslam_relocalization_policies plugins/glue/relocalization_policies_export.cpp)
add_library(acslam_path_planners plugins/glue/path_planners_export.cpp)
set(ACSLAM_PLUGIN_LIBS acslam_frontier_detectors acslam_frontier_filters acslam_utility_functions
    acslam_goal_allocators acslam_relocalization_policies acslam_path_planners)
foreach(lib ${ACSLAM_PLUGIN_LIBS})
  target_compile_options(${lib} PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(${lib} acslam_plugin_algorithms ${catkin_LIBRARIES})
endforeach()

# --- experiment: simulator + SLAM + executor, plain C++ ---------------------------------------
add_library(acslam_experiment experiment/src/runner.cpp experiment/src/settings.cpp experiment/src/uav_survey.cpp)
target_compile_options(acslam_experiment PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_experiment acslam_sim acslam_core ${OpenCV_LIBS} yaml-cpp)

# --- ROS glue --------------------------------------------------------------------------------
add_library(acslam_ros ros/src/plugin_host.cpp ros/src/conversions.cpp ros/src/sim_conversions.cpp
  ros/src/slam_conversions.cpp ros/src/experiment_launcher.cpp)
target_compile_options(acslam_ros PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_ros acslam_experiment acslam_sim acslam_core ${catkin_LIBRARIES})
add_dependencies(acslam_ros ${PROJECT_NAME}_generate_messages_cpp)
# what only the nodes use (publishers of a visualised run, the distributed nodes' glue): apart,
# so that the unit tests and the CLI binaries do not build it
add_library(acslam_ros_nodes ros/src/experiment_visualizer.cpp ros/src/distributed.cpp)
target_compile_options(acslam_ros_nodes PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_ros_nodes acslam_ros ${catkin_LIBRARIES})

add_executable(acslam_experiment_cli tools/experiment_main.cpp)
set_target_properties(acslam_experiment_cli PROPERTIES OUTPUT_NAME acslam_experiment)
target_compile_options(acslam_experiment_cli PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_experiment_cli acslam_ros ${catkin_LIBRARIES})
add_dependencies(acslam_experiment_cli ${ACSLAM_PLUGIN_LIBS})

add_executable(acslam_cli tools/cli_main.cpp)
target_compile_options(acslam_cli PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(acslam_cli acslam_ros acslam_core)

add_executable(frontier_node ros/nodes/frontier_node.cpp)
target_compile_options(frontier_node PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(frontier_node acslam_ros acslam_core ${catkin_LIBRARIES})

add_executable(experiment ros/nodes/experiment_node.cpp)
target_compile_options(experiment PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(experiment acslam_ros_nodes acslam_ros ${catkin_LIBRARIES})
add_dependencies(experiment ${ACSLAM_PLUGIN_LIBS})

add_executable(sim_ode ros/nodes/sim_ode_node.cpp)
target_compile_options(sim_ode PRIVATE ${ACSLAM_WARNINGS})
target_link_libraries(sim_ode acslam_ros acslam_sim ${catkin_LIBRARIES})

# the distributed nodes (launch/distributed.launch, launch/agent.launch)
foreach(n agent_node server_node map_merger_node iou_mapper_node experiment_monitor)
  add_executable(${n} ros/nodes/${n}.cpp)
  target_compile_options(${n} PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(${n} acslam_ros_nodes acslam_ros ${catkin_LIBRARIES})
  add_dependencies(${n} ${ACSLAM_PLUGIN_LIBS} ${PROJECT_NAME}_generate_messages_cpp)
endforeach()

install(TARGETS acslam_core acslam_ros acslam_ros_nodes acslam_sim acslam_experiment acslam_plugin_algorithms ${ACSLAM_PLUGIN_LIBS}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS acslam_cli acslam_sim_cli acslam_experiment_cli experiment frontier_node sim_ode agent_node server_node
        map_merger_node iou_mapper_node experiment_monitor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY core/include/ plugins/include/ ros/include/ sim_ode/include/ experiment/include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY plugin_descriptions launch config maps worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The fuzz build's source list linked alone (fuzz/sources.cmake): a source missing there fails
# this build, not only CI's fuzz build.
include(fuzz/sources.cmake)
add_executable(fuzz_sources_link_check fuzz/link_check.cpp ${ACSLAM_FUZZ_SOURCES})
target_include_directories(fuzz_sources_link_check PRIVATE fuzz)
get_filename_component(ACSLAM_LINK_CHECK_ROOT ${PROJECT_SOURCE_DIR} REALPATH)
target_compile_definitions(fuzz_sources_link_check PRIVATE ACSLAM_SOURCE_DIR="${ACSLAM_LINK_CHECK_ROOT}")
target_link_libraries(fuzz_sources_link_check ${OpenCV_LIBS} yaml-cpp ${TINYXML2_LIBRARIES})

# --- tests -----------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # acslam_unit_tests: every gtest binary but test_experiment_bag (it drives the experiment node)
  # and what each needs, as one target that builds in parallel; scripts/acslam test --sanitize
  # --quick builds this, not the ROS nodes
  add_custom_target(acslam_unit_tests)
  get_filename_component(ACSLAM_REAL_SOURCE_DIR ${PROJECT_SOURCE_DIR} REALPATH)
  set(ACSLAM_TEST_DEFS
      ACSLAM_SOURCE_DIR="${ACSLAM_REAL_SOURCE_DIR}"
      ACSLAM_SHARED_DIR="${ACSLAM_REAL_SOURCE_DIR}/../shared")
  # Algorithm tests: plain gtest, no ROS master, no pluginlib.
  foreach(t test_grid_map_io test_parameters_config test_frontier_detectors test_mapping_uncertainty test_pose_graph
            test_exploration_plugins test_executor test_baseline_plugins test_distributed_core test_memory_tuning)
    catkin_add_gtest(${t} test/${t}.cpp)
    add_dependencies(acslam_unit_tests ${t})
    target_compile_definitions(${t} PRIVATE ${ACSLAM_TEST_DEFS})
    target_compile_options(${t} PRIVATE ${ACSLAM_WARNINGS})
    target_link_libraries(${t} acslam_plugin_algorithms acslam_core gtest_main)
  endforeach()
  # Simulator tests: plain gtest.
  foreach(t test_sim_world test_sim_physics test_sim_sensors test_slam_tracking test_depth_icp test_orb_features test_oracle)
    catkin_add_gtest(${t} test/${t}.cpp)
    add_dependencies(acslam_unit_tests ${t})
    target_compile_definitions(${t} PRIVATE ${ACSLAM_TEST_DEFS})
    target_compile_options(${t} PRIVATE ${ACSLAM_WARNINGS})
    target_link_libraries(${t} acslam_sim acslam_core ${OpenCV_LIBS} gtest_main)
  endforeach()
  # The fuzz targets' regression inputs (test/fixtures/fuzz), through fuzz/fuzz_targets.h.
  catkin_add_gtest(test_fuzz_regressions test/test_fuzz_regressions.cpp)
  add_dependencies(acslam_unit_tests test_fuzz_regressions)
  target_compile_definitions(test_fuzz_regressions PRIVATE ${ACSLAM_TEST_DEFS})
  target_include_directories(test_fuzz_regressions PRIVATE fuzz)
  target_compile_options(test_fuzz_regressions PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_fuzz_regressions acslam_experiment acslam_sim acslam_core yaml-cpp gtest_main)
  # Through pluginlib (needs the package environment, no master) and through the CLI binary.
  foreach(t test_plugin_conformance test_cli test_campaign test_ros_conversions test_slam_tour)
    catkin_add_gtest(${t} test/${t}.cpp)
    add_dependencies(acslam_unit_tests ${t})
    target_compile_definitions(${t} PRIVATE ${ACSLAM_TEST_DEFS}
                               ACSLAM_CLI="$<TARGET_FILE:acslam_cli>" ACSLAM_SIM_CLI="$<TARGET_FILE:acslam_sim_cli>"
                               ACSLAM_EXPERIMENT_CLI="$<TARGET_FILE:acslam_experiment_cli>")
    target_compile_options(${t} PRIVATE ${ACSLAM_WARNINGS})
    target_link_libraries(${t} acslam_ros acslam_core ${catkin_LIBRARIES} gtest_main)
    add_dependencies(${t} acslam_cli acslam_sim_cli acslam_experiment_cli ${ACSLAM_PLUGIN_LIBS})
  endforeach()

  # experiment.launch record:=true through roslaunch (its own master), read with rosbag's storage API.
  find_package(rosbag_storage REQUIRED)
  catkin_add_gtest(test_experiment_bag test/test_experiment_bag.cpp)
  target_compile_definitions(test_experiment_bag PRIVATE ${ACSLAM_TEST_DEFS}
                             ACSLAM_EXPERIMENT_CLI="$<TARGET_FILE:acslam_experiment_cli>")
  target_include_directories(test_experiment_bag SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS})
  target_compile_options(test_experiment_bag PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_experiment_bag acslam_core ${rosbag_storage_LIBRARIES} ${catkin_LIBRARIES} yaml-cpp gtest_main)
  add_dependencies(test_experiment_bag experiment acslam_experiment_cli ${ACSLAM_PLUGIN_LIBS})

  add_rostest_gtest(test_frontier_node_ros test/rostest/frontier_node.test test/rostest/test_frontier_node.cpp)
  target_compile_definitions(test_frontier_node_ros PRIVATE ${ACSLAM_TEST_DEFS})
  target_compile_options(test_frontier_node_ros PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_frontier_node_ros acslam_ros acslam_core ${catkin_LIBRARIES})
  add_dependencies(test_frontier_node_ros frontier_node ${ACSLAM_PLUGIN_LIBS})

  add_rostest_gtest(test_experiment_ros test/rostest/experiment_two_rooms.test test/rostest/test_experiment_node.cpp)
  add_rostest(test/rostest/experiment_presets.test DEPENDENCIES test_experiment_ros)
  target_compile_options(test_experiment_ros PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_experiment_ros ${catkin_LIBRARIES} yaml-cpp)
  add_dependencies(test_experiment_ros experiment ${ACSLAM_PLUGIN_LIBS})

  add_rostest_gtest(test_experiment_viz_ros test/rostest/experiment_visualize.test test/rostest/test_experiment_viz.cpp)
  target_compile_options(test_experiment_viz_ros PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_experiment_viz_ros ${catkin_LIBRARIES})
  add_dependencies(test_experiment_viz_ros experiment ${ACSLAM_PLUGIN_LIBS})

  add_rostest_gtest(test_sim_ode_ros test/rostest/sim_ode.test test/rostest/test_sim_ode_node.cpp)
  target_compile_options(test_sim_ode_ros PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_sim_ode_ros ${catkin_LIBRARIES})
  add_dependencies(test_sim_ode_ros sim_ode)
  # the distributed nodes: one test binary, one .test file per scenario
  add_rostest_gtest(test_distributed_ros test/rostest/distributed_two_rooms.test test/rostest/test_distributed.cpp)
  target_compile_options(test_distributed_ros PRIVATE ${ACSLAM_WARNINGS})
  target_link_libraries(test_distributed_ros yaml-cpp ${catkin_LIBRARIES})
  add_dependencies(test_distributed_ros sim_ode agent_node server_node map_merger_node iou_mapper_node experiment_monitor
                   ${PROJECT_NAME}_generate_messages_cpp)
  foreach(f distributed_kill_agent distributed_restart_server interop_move_base)
    add_rostest(test/rostest/${f}.test DEPENDENCIES test_distributed_ros)
  endforeach()
endif()
