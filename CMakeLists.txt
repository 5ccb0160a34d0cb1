cmake_minimum_required(VERSION 3.18)
project(screwkit VERSION 0.1.0 LANGUAGES CXX)

option(SCREWKIT_BUILD_PYTHON "Build the pybind11 extension screwkit._core" OFF)
option(SCREWKIT_BUILD_BENCH "Build the C++ benchmarks in bench/" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FindEigenScrewkit)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

file(GLOB_RECURSE SCREWKIT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp")
add_library(screwkit ${SCREWKIT_SOURCES})
add_library(screwkit::screwkit ALIAS screwkit)
target_include_directories(screwkit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(screwkit PUBLIC Eigen3::Eigen Threads::Threads)  # threads: ik/batch.hpp
target_compile_features(screwkit PUBLIC cxx_std_17)
target_compile_options(screwkit PRIVATE -Wall -Wextra -Wpedantic)
# Linked into a shared object (the Python extension, or a user's), default visibility would make
# every call between screwkit's own functions an interposable PLT call and every table a GOT load.
set_target_properties(screwkit PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set_target_properties(screwkit PROPERTIES EXPORT_NAME screwkit)

install(TARGETS screwkit EXPORT screwkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  COMPONENT cpp)
install(DIRECTORY cpp/include/screwkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT cpp)
install(EXPORT screwkitTargets NAMESPACE screwkit::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/screwkit COMPONENT cpp)
configure_package_config_file(cmake/screwkitConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/screwkitConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/screwkit)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/screwkitConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/screwkitConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/screwkitConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/screwkit COMPONENT cpp)

if(SCREWKIT_BUILD_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  if(NOT pybind11_DIR)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB SCREWKIT_BINDINGS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings/*.cpp")
  pybind11_add_module(_core ${SCREWKIT_BINDINGS})
  target_link_libraries(_core PRIVATE screwkit)
  target_compile_options(_core PRIVATE -Wall -Wextra)
  install(TARGETS _core LIBRARY DESTINATION . COMPONENT python EXCLUDE_FROM_ALL)
endif()

if(SCREWKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
