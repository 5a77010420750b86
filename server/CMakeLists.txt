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
    gtest_discover_tests(mitralsph_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
endif()
