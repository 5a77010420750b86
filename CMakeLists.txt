cmake_minimum_required(VERSION 3.25)
project(MitralSPH VERSION 0.1.0 LANGUAGES C CXX)

# Optimised release build by default: the solver is numerics-bound.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# sqrt without errno (nothing reads it): otherwise a sqrt is a possible library call that
# "clobbers memory", and no pair loop that takes a distance can be vectorised.
add_compile_options(-fno-math-errno)

option(MITRALSPH_BUILD_TESTS "Build the test suites" ON)
option(MITRALSPH_BUILD_SERVER "Build the HTTP server" ON)
option(MITRALSPH_NATIVE "Tune for this CPU (-march=native)" OFF)
if(MITRALSPH_NATIVE)
  add_compile_options(-march=native)
endif()
# Issue 8: the unit tests run once under ASan+UBSan (tests/sanitize/run.sh), and the fuzz
# harnesses (clang's libFuzzer) are built with the same sanitizers in their own build folder.
option(MITRALSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MITRALSPH_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(MITRALSPH_SANITIZE OR MITRALSPH_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MITRALSPH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)

add_subdirectory(solver)
if(MITRALSPH_BUILD_SERVER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(MITRALSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MITRALSPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
