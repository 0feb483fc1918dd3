cmake_minimum_required(VERSION 3.25)
project(persontrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 like the SDK figures we compare against; Release would otherwise be -O3.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(PERSONTRACK_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(PERSONTRACK_TSAN "Build with -fsanitize=thread" OFF)
option(PERSONTRACK_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(PERSONTRACK_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
if(PERSONTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PERSONTRACK_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)    # text on render --labels pictures
find_package(Fontconfig REQUIRED)  # finds the font file for it
find_package(benchmark REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto's EVP md5 for the decode digest
find_package(SQLite3 REQUIRED)  # the zone counts history (libsqlite3-dev)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters segmentation)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)  # output.mqtt (docs/mqtt.md)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# ccache (tools/install-deps brings it) makes the builds of a fresh clone, as in CI, cheap.
find_program(PT_CCACHE ccache)
if(PT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${PT_CCACHE}")
endif()

set(PT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding ouster-samples/ and paper/")

# One static library per layer; layers depend downward only (docs/design.md).
function(persontrack_layer name dir)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    set(scope PUBLIC)
  else()  # a layer not written yet
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${name} ${scope} "${CMAKE_SOURCE_DIR}/include")
  target_link_libraries(${name} ${scope} ${ARGN})
endfunction()

persontrack_layer(pt_ouster ouster nlohmann_json::nlohmann_json OpenSSL::Crypto Boost::boost Eigen3::Eigen)
persontrack_layer(pt_io io pt_ouster PkgConfig::PCAP Boost::boost Threads::Threads)
persontrack_layer(pt_perception perception pt_ouster Eigen3::Eigen)
# The range's square root vectorises only without errno (its argument is never negative).
set_source_files_properties(src/perception/scan_points.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
persontrack_layer(pt_sim sim pt_io pt_ouster pt_zones yaml-cpp Eigen3::Eigen PNG::PNG nlohmann_json::nlohmann_json)
persontrack_layer(pt_eval eval pt_perception pt_zones nlohmann_json::nlohmann_json)  # score.cpp assigns with perception/assignment.h
persontrack_layer(pt_output output pt_perception Boost::boost nlohmann_json::nlohmann_json Threads::Threads
                  PkgConfig::MOSQUITTO)
# The live view's page, embedded (docs/live-view.md): the HTML becomes a string in pt_output.
set(pt_live_page "${CMAKE_SOURCE_DIR}/src/output/live_page.html")
file(READ "${pt_live_page}" PT_LIVE_PAGE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${pt_live_page}")
configure_file(src/output/live_page.cpp.in "${CMAKE_BINARY_DIR}/generated/live_page.cpp" @ONLY)
target_sources(pt_output PRIVATE "${CMAKE_BINARY_DIR}/generated/live_page.cpp")
# Zones, lines, counters and the site frame (docs/zones.md); below the daemon and eval.
persontrack_layer(pt_zones zones pt_output pt_perception yaml-cpp nlohmann_json::nlohmann_json
                  SQLite::SQLite3)
# Tracks of several daemons fused in the site frame (docs/fusion.md).
persontrack_layer(pt_fusion fusion pt_zones pt_output nlohmann_json::nlohmann_json PkgConfig::MOSQUITTO
                  Boost::boost Threads::Threads)
persontrack_layer(pt_daemon daemon pt_zones pt_output pt_perception pt_io pt_ouster spdlog::spdlog yaml-cpp
                  PkgConfig::SYSTEMD Boost::boost Threads::Threads)

# The PCL baseline a user would write instead (bench --baseline); kept out of the pipeline.
file(GLOB baseline_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/perception/baseline/*.cpp")
if(baseline_srcs)
  add_library(pt_pcl_baseline STATIC ${baseline_srcs})
  target_include_directories(pt_pcl_baseline PUBLIC "${CMAKE_SOURCE_DIR}/include" ${PCL_INCLUDE_DIRS})
  target_compile_definitions(pt_pcl_baseline PRIVATE ${PCL_DEFINITIONS})
  # Only the PCL libraries the baseline uses, by file: Debian's imported pcl_* targets carry
  # VTK (whose VTK::mpi wants MPI::MPI_C) in their link interface and break the generate step.
  foreach(c common filters segmentation search kdtree)
    find_library(PT_PCL_${c}_LIB pcl_${c} REQUIRED)
    list(APPEND pt_pcl_libs ${PT_PCL_${c}_LIB})
  endforeach()
  target_link_libraries(pt_pcl_baseline PUBLIC pt_perception ${pt_pcl_libs})
else()
  add_library(pt_pcl_baseline INTERFACE)
endif()

# persontrack: the toolkit; one file per subcommand under src/apps/cli/.
file(GLOB cli_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/apps/cli/*.cpp")
add_executable(persontrack src/apps/persontrack.cpp ${cli_srcs})
target_link_libraries(persontrack PRIVATE pt_fusion pt_daemon pt_zones pt_sim pt_eval pt_output pt_perception
                      pt_pcl_baseline pt_io pt_ouster CLI11::CLI11 spdlog::spdlog benchmark::benchmark
                      Freetype::Freetype Fontconfig::Fontconfig)
target_compile_definitions(persontrack PRIVATE PERSONTRACK_VERSION="${PROJECT_VERSION}")

if(EXISTS "${CMAKE_SOURCE_DIR}/src/apps/persontrackd.cpp")
  add_executable(persontrackd src/apps/persontrackd.cpp)
  target_link_libraries(persontrackd PRIVATE pt_daemon CLI11::CLI11 spdlog::spdlog)
  target_compile_definitions(persontrackd PRIVATE PERSONTRACK_VERSION="${PROJECT_VERSION}")
  install(TARGETS persontrackd RUNTIME DESTINATION bin)
endif()
add_compile_definitions(PERSONTRACK_VERSION_STRING="${PROJECT_VERSION}")

install(TARGETS persontrack RUNTIME DESTINATION bin)
install(DIRECTORY include/persontrack DESTINATION include)
install(DIRECTORY config/ DESTINATION share/persontrack/config)
install(DIRECTORY systemd/ DESTINATION share/persontrack/systemd)

# Google Benchmark micro-benchmarks (not run by ctest): bench/*.cpp -> bench_<name>.
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/bench/*.cpp")
foreach(src ${bench_srcs})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE pt_daemon pt_output pt_sim pt_perception pt_io pt_ouster
                        benchmark::benchmark)
  target_compile_definitions(${stem} PRIVATE PT_SHARED_DIR="${PT_SHARED_DIR}"
                             PT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

if(PERSONTRACK_FUZZ)
  file(GLOB fuzz_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/fuzz/*.cpp")
  foreach(src ${fuzz_srcs})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_compile_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${stem} PRIVATE pt_daemon pt_io pt_ouster)
  endforeach()
endif()

if(PERSONTRACK_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  # The checkout's paths reach one small file only, so the rest compiles alike in every clone.
  add_library(pt_test_paths STATIC tests/support/paths.cpp)
  target_include_directories(pt_test_paths PUBLIC "${CMAKE_SOURCE_DIR}/tests")
  target_link_libraries(pt_test_paths PUBLIC Catch2::Catch2)
  target_compile_definitions(pt_test_paths PRIVATE
    PT_SHARED_DIR="${PT_SHARED_DIR}" PT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # tests/<layer>/*.cpp -> test_<layer>, so each layer's suite builds on its own.
  file(GLOB test_dirs LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/tests/*")
  foreach(dir ${test_dirs})
    get_filename_component(layer ${dir} NAME)
    if(NOT IS_DIRECTORY ${dir} OR layer STREQUAL "bench" OR layer STREQUAL "fuzz" OR layer STREQUAL "support")
      continue()
    endif()
    file(GLOB srcs CONFIGURE_DEPENDS "${dir}/*.cpp")
    if(NOT srcs)
      continue()
    endif()
    add_executable(test_${layer} tests/main.cpp ${srcs})
    target_include_directories(test_${layer} PRIVATE "${CMAKE_SOURCE_DIR}/tests")
    target_link_libraries(test_${layer} PRIVATE Catch2::Catch2 pt_test_paths pt_fusion pt_daemon pt_zones
                          pt_sim pt_eval pt_output pt_perception pt_pcl_baseline pt_io pt_ouster)
    add_dependencies(test_${layer} persontrack)
    if(TARGET persontrackd)
      add_dependencies(test_${layer} persontrackd)
    endif()
    # A test that printed PT_SKIP's marker (tests/support/paths.h) counts as skipped, not passed.
    # -w NoTests: a ctest name that matches no test case (ctest splits names at ';') fails
    # instead of passing with "No tests ran".
    catch_discover_tests(test_${layer} TEST_PREFIX "${layer}: "
                         EXTRA_ARGS -w NoTests
                         WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
                         PROPERTIES SKIP_REGULAR_EXPRESSION "PT_TEST_SKIPPED: ")
  endforeach()
  # Functions fit on a screen: none in src/ over 80 lines (tools/check-function-size), and the
  # checker itself finds a long function in made-up code.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME "code: no function over 80 lines"
             COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/check-function-size
                     --root ${CMAKE_SOURCE_DIR})
    add_test(NAME "code: check-function-size self-test"
             COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/check-function-size --self-test)
  endif()
  # The live view in headless chromium (tests/browser/run): 77 = skipped (no chromium or npm).
  add_test(NAME "browser: live view in headless chromium"
           COMMAND ${CMAKE_SOURCE_DIR}/tests/browser/run ${CMAKE_BINARY_DIR})
  set_tests_properties("browser: live view in headless chromium" PROPERTIES SKIP_RETURN_CODE 77
                       TIMEOUT 600 RUN_SERIAL TRUE)
  # test_ouster reads `persontrack dump --format pcd` back with PCL's own reader (by file, as the
  # baseline links PCL: the imported targets drag VTK in).
  if(TARGET test_ouster)
    find_library(PT_PCL_io_LIB pcl_io REQUIRED)
    find_library(PT_PCL_common_LIB pcl_common REQUIRED)
    target_include_directories(test_ouster PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(test_ouster PRIVATE ${PT_PCL_io_LIB} ${PT_PCL_common_LIB})
  endif()
endif()
