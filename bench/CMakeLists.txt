# C++ benchmarks: screwkit vs Pinocchio side by side (see README.md in this directory).
# Configured from the top level with -DSCREWKIT_BUILD_BENCH=ON. Pinocchio is optional: it is looked
# up in the pin wheel's cmeel prefix (<site-packages>/cmeel.prefix, found through the Python
# interpreter) or on CMAKE_PREFIX_PATH; without it only the screwkit timings are built.

option(SCREWKIT_BENCH_PINOCCHIO "Benchmark against Pinocchio when it can be found" ON)

# The benchmark sources get exactly the flags of the screwkit library (CMAKE_BUILD_TYPE, Release =
# -O3 -DNDEBUG from the top level); nothing here adds -march or other optimisation flags, so the
# header-only Pinocchio build below is compiled exactly like screwkit.
add_executable(bench_kinematics_screwkit bench_kinematics.cpp)
target_link_libraries(bench_kinematics_screwkit PRIVATE screwkit)
target_compile_definitions(bench_kinematics_screwkit PRIVATE SCREWKIT_BENCH_PINOCCHIO=0)

# Closed-form IK, screwkit only (the anchors EAIK and IK-Geo are timed from Python by bench_ik.py).
add_executable(bench_ik bench_ik.cpp)
target_link_libraries(bench_ik PRIVATE screwkit)

# General 6R IK, screwkit only (IK-Geo is timed from Python by bench_general_6r.py, same arms and poses).
add_executable(bench_general_6r bench_general_6r.cpp)
target_link_libraries(bench_general_6r PRIVATE screwkit)

# Interpolated motions and path-following IK, screwkit only (bench_motion.py: the same from Python).
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE screwkit)

# Variational integrators: µs per step against the number of links (bench_variational.py: anchors).
add_executable(bench_variational bench_variational.cpp)
target_link_libraries(bench_variational PRIVATE screwkit)

if(SCREWKIT_BENCH_PINOCCHIO)
  if(NOT pinocchio_DIR)
    find_package(Python COMPONENTS Interpreter QUIET)
    if(Python_EXECUTABLE)
      execute_process(
        COMMAND "${Python_EXECUTABLE}" -c
                "import os, cmeel; print(os.path.normpath(os.path.join(os.path.dirname(cmeel.__file__), '..', 'cmeel.prefix')))"
        OUTPUT_VARIABLE _bench_cmeel_prefix
        OUTPUT_STRIP_TRAILING_WHITESPACE
        RESULT_VARIABLE _bench_cmeel_rc
        ERROR_QUIET)
      if(_bench_cmeel_rc EQUAL 0 AND EXISTS "${_bench_cmeel_prefix}/lib/cmake/pinocchio")
        # Pinocchio's config re-finds its dependencies (Boost, urdfdom, coal, OpenMP) from the same prefix.
        list(APPEND CMAKE_PREFIX_PATH "${_bench_cmeel_prefix}")
        set(pinocchio_DIR "${_bench_cmeel_prefix}/lib/cmake/pinocchio")
      endif()
    endif()
  endif()
  # pinocchioConfig.cmake calls find_dependency(X REQUIRED) for its dependencies, which is fatal even
  # under QUIET: look for them quietly first, so a missing one skips Pinocchio instead of failing.
  find_package(urdfdom_headers CONFIG QUIET)
  if(NOT urdfdom_headers_FOUND)
    # The cmeel wheels ship urdfdom but no urdfdom_headers CMake package; the benchmarks use neither.
    set(urdfdom_headers_DIR "${CMAKE_CURRENT_SOURCE_DIR}/cmake/urdfdom_headers")
    find_package(urdfdom_headers CONFIG QUIET)
  endif()
  if(POLICY CMP0167)
    cmake_policy(SET CMP0167 NEW)  # find Boost through its own BoostConfig.cmake (cmeel ships one)
  endif()
  find_package(Boost QUIET COMPONENTS filesystem serialization)
  find_package(urdfdom CONFIG QUIET)
  find_package(OpenMP QUIET COMPONENTS CXX)
  find_package(coal CONFIG QUIET)
  set(_bench_pin_deps_ok TRUE)
  foreach(_dep Boost urdfdom OpenMP coal)
    if(NOT ${_dep}_FOUND)
      set(_bench_pin_deps_ok FALSE)
      message(STATUS "screwkit bench: Pinocchio dependency ${_dep} not found")
    endif()
  endforeach()
  if(_bench_pin_deps_ok)
    find_package(pinocchio CONFIG QUIET)
  endif()
  if(pinocchio_FOUND AND TARGET pinocchio::pinocchio_headers)
    message(STATUS "screwkit bench: Pinocchio ${pinocchio_VERSION} from ${pinocchio_DIR}")
    # Header-only: the Pinocchio templates are instantiated in bench_kinematics.cpp with the same
    # compiler and flags as screwkit. pinocchio_headers carries the Boost.MPL/Fusion limits
    # (BOOST_MPL_LIMIT_LIST_SIZE=30, ...) that Pinocchio's headers require.
    add_executable(bench_kinematics bench_kinematics.cpp)
    target_link_libraries(bench_kinematics PRIVATE screwkit pinocchio::pinocchio_headers)
    target_compile_definitions(bench_kinematics PRIVATE SCREWKIT_BENCH_PINOCCHIO=1)
    # As shipped: pinocchio_default adds PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, so the algorithms
    # (forwardKinematics, computeJointJacobians, getJointJacobian, ...) are the explicit
    # instantiations compiled into the wheel's libpinocchio_default.so.
    if(TARGET pinocchio::pinocchio_default)
      add_executable(bench_kinematics_pinlib bench_kinematics.cpp)
      target_link_libraries(bench_kinematics_pinlib PRIVATE screwkit pinocchio::pinocchio_default)
      target_compile_definitions(bench_kinematics_pinlib PRIVATE SCREWKIT_BENCH_PINOCCHIO=2)
    endif()
  else()
    message(STATUS "screwkit bench: Pinocchio not found (pip install pin, or set pinocchio_DIR); "
                   "building the screwkit-only benchmark")
  endif()
endif()
