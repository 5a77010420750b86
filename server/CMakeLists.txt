# mitralsph-server: the simulation service around the solver library.
find_package(Boost 1.81 REQUIRED)
find_package(SQLite3 REQUIRED)
# Token hashing and HTTPS.
find_package(OpenSSL REQUIRED)

file(GLOB_RECURSE SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)

# Everything but main, so the unit tests link the same code.
add_library(mitralsph_server_core STATIC ${SERVER_SOURCES})
target_include_directories(mitralsph_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitralsph_server_core PUBLIC mitralsph_solver Boost::headers
                                                   SQLite::SQLite3 OpenSSL::SSL OpenSSL::Crypto
                                                   Threads::Threads)
target_compile_definitions(mitralsph_server_core PUBLIC BOOST_ASIO_NO_DEPRECATED
                                                        BOOST_BEAST_USE_STD_STRING_VIEW)
target_compile_options(mitralsph_server_core PRIVATE -Wall -Wextra)

# The web viewer (clients/web), compiled in: the server serves these files and no others.
set(WEB_DIR ${PROJECT_SOURCE_DIR}/clients/web)
file(GLOB WEB_ASSETS CONFIGURE_DEPENDS RELATIVE ${WEB_DIR}
     ${WEB_DIR}/*.html ${WEB_DIR}/*.js ${WEB_DIR}/*.css)
list(TRANSFORM WEB_ASSETS PREPEND ${WEB_DIR}/ OUTPUT_VARIABLE WEB_ASSET_PATHS)
set(WEB_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets.cpp)
add_custom_command(
  OUTPUT ${WEB_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${WEB_ASSETS_CPP} -DSOURCE_DIR=${WEB_DIR}
          "-DFILES=${WEB_ASSETS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  DEPENDS ${WEB_ASSET_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  COMMENT "Compiling clients/web into the server" VERBATIM)
target_sources(mitralsph_server_core PRIVATE ${WEB_ASSETS_CPP})

add_executable(mitralsph-server ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
target_link_libraries(mitralsph-server PRIVATE mitralsph_server_core)

if(MITRALSPH_BUILD_TESTS)
  # The top level enables testing after adding this folder; tests here need it now.
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB SERVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  if(SERVER_TEST_SOURCES)
    add_executable(mitralsph_server_tests ${SERVER_TEST_SOURCES})
    target_link_libraries(mitralsph_server_tests PRIVATE mitralsph_server_core GTest::gtest_main)
    target_compile_definitions(mitralsph_server_tests PRIVATE
                               MITRALSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(mitralsph_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
endif()
