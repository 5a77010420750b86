# The solver library: knows nothing of HTTP, SQLite or jobs.
file(GLOB_RECURSE SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mitralsph_solver STATIC ${SOLVER_SOURCES})
target_include_directories(mitralsph_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(mitralsph_solver PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                              OpenMP::OpenMP_CXX Threads::Threads
                                       PRIVATE ${HDF5_C_LIBRARIES})
target_compile_definitions(mitralsph_solver PRIVATE ${HDF5_DEFINITIONS}
  MITRALSPH_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/api")
target_compile_options(mitralsph_solver PRIVATE -Wall -Wextra)

add_executable(mitralsph apps/mitralsph_main.cpp)
target_link_libraries(mitralsph PRIVATE mitralsph_solver)
