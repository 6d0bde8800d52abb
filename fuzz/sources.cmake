# The sources the fuzz targets' parsers need, relative to the repository: fuzz/CMakeLists.txt
# compiles them for libFuzzer, and the main build links them alone into
# fuzz_sources_link_check, so that a source missing here fails `scripts/acslam test`'s build
# instead of only CI's fuzz build.
set(ACSLAM_FUZZ_SOURCES
  core/src/config.cpp
  core/src/fs_utils.cpp
  core/src/grid_map.cpp
  core/src/map_io.cpp
  core/src/parameters.cpp
  core/src/plugin_catalog.cpp
  sim_ode/src/world.cpp
  sim_ode/src/geometry.cpp
  experiment/src/settings.cpp)
