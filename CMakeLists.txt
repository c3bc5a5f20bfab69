cmake_minimum_required(VERSION 3.20)
project(anechoic_lab LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ANECHOIC_SANITIZE "Build the native tests with ASan and UBSan" OFF)
option(ANECHOIC_FUZZ "Build the libFuzzer targets (clang only)" OFF)

# Header-only dependencies from Debian: Eigen 3.4, KissFFT's C++ template, fast_float.
# They live in /usr/include, which must never be an include path of the wasm build
# (glibc headers would shadow Emscripten's), so each is staged into the build tree.
find_path(EIGEN3_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 /usr/local/include/eigen3
          NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH REQUIRED)
find_path(KISSFFT_DIR kissfft.hh PATHS /usr/include/kissfft /usr/local/include/kissfft
          NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH REQUIRED)
find_path(FAST_FLOAT_DIR fast_float.h PATHS /usr/include/fast_float /usr/local/include/fast_float
          NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH REQUIRED)
find_path(NLOHMANN_JSON_DIR json.hpp PATHS /usr/include/nlohmann /usr/local/include/nlohmann
          NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH REQUIRED)
file(STRINGS ${EIGEN3_INCLUDE_DIR}/Eigen/src/Core/util/Macros.h EIGEN_WORLD LIMIT_COUNT 1
     REGEX "#define EIGEN_WORLD_VERSION")
file(STRINGS ${EIGEN3_INCLUDE_DIR}/Eigen/src/Core/util/Macros.h EIGEN_MAJOR LIMIT_COUNT 1
     REGEX "#define EIGEN_MAJOR_VERSION")
if(NOT EIGEN_WORLD MATCHES " 3$" OR NOT EIGEN_MAJOR MATCHES " 4$")
  message(FATAL_ERROR "Eigen 3.4 is required (found ${EIGEN_WORLD} ${EIGEN_MAJOR} in ${EIGEN3_INCLUDE_DIR})")
endif()
set(ANECHOIC_DEPS_DIR ${CMAKE_BINARY_DIR}/deps/include)
file(MAKE_DIRECTORY ${ANECHOIC_DEPS_DIR})
file(CREATE_LINK ${KISSFFT_DIR} ${ANECHOIC_DEPS_DIR}/kissfft SYMBOLIC)
file(CREATE_LINK ${FAST_FLOAT_DIR} ${ANECHOIC_DEPS_DIR}/fast_float SYMBOLIC)
file(CREATE_LINK ${NLOHMANN_JSON_DIR} ${ANECHOIC_DEPS_DIR}/nlohmann SYMBOLIC)

if(ANECHOIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- core: plain C++17, no Emscripten ---------------------------------------
# One static library per stage of the pipeline (wasm/core/<stage>/). A stage's headers are on
# the include path only of the stages that link it, so the layering is enforced by the build:
#   portable -> io, math;  io -> kinematics -> gait -> pipeline -> synthesis -> stimuli;  math -> separation, emotion -> pipeline;
#   demo (generated data) sits beside the pipeline and nothing of the product links it.
set(ANECHOIC_CORE_DIR ${CMAKE_SOURCE_DIR}/wasm/core)
# The app version the stimulus manifests record: package.json's, for the CLI and the page alike.
file(READ ${CMAKE_SOURCE_DIR}/package.json ANECHOIC_PACKAGE_JSON)
string(JSON ANECHOIC_APP_VERSION GET ${ANECHOIC_PACKAGE_JSON} version)
function(anechoic_stage stage)
  file(GLOB sources CONFIGURE_DEPENDS ${ANECHOIC_CORE_DIR}/${stage}/*.cpp)
  add_library(anechoic_${stage} STATIC ${sources})
  target_include_directories(anechoic_${stage} PUBLIC ${ANECHOIC_CORE_DIR}/${stage})
  target_include_directories(anechoic_${stage} SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${ANECHOIC_DEPS_DIR})
  target_compile_options(anechoic_${stage} PRIVATE -Wall -Wextra -Werror)
  if(ARGN)
    target_link_libraries(anechoic_${stage} PUBLIC ${ARGN})
  endif()
  if(EMSCRIPTEN)
    target_compile_options(anechoic_${stage} PUBLIC -fexceptions)
  endif()
endfunction()
find_package(Threads REQUIRED)
# portable: the arithmetic with the same bits in every build (trig, quaternions, random draws). Its
# own stage so that io needs no math: the sanitizer run builds io alone, without Eigen's SVD.
anechoic_stage(portable)
anechoic_stage(math anechoic_portable Threads::Threads)
anechoic_stage(io anechoic_portable)
anechoic_stage(kinematics anechoic_io anechoic_math)
anechoic_stage(gait anechoic_kinematics)
anechoic_stage(separation anechoic_io anechoic_math)  # io: json_read.hpp only
anechoic_stage(emotion anechoic_math)
anechoic_stage(pipeline anechoic_gait anechoic_separation anechoic_emotion)
anechoic_stage(synthesis anechoic_pipeline)
anechoic_stage(stimuli anechoic_synthesis)
anechoic_stage(demo anechoic_io anechoic_separation)
# Everything the bindings, the CLI and the benchmarks use.
add_library(anechoic_core INTERFACE)
target_link_libraries(anechoic_core INTERFACE anechoic_stimuli anechoic_demo)

if(EMSCRIPTEN)
  # ---- wasm: core + thin Embind layer -> ES module + .wasm in public/wasm ----
  # -O3, no -msimd128, no LTO: measured against each (docs/separation.md, "The wasm build's flags"):
  # neither was faster, LTO slower. The link's level and the output folder are cache variables so
  # that other builds can be measured side by side (tests/support/wasm.mjs: ANECHOIC_WASM_DIR).
  set(ANECHOIC_WASM_LINK_OPT -O3 CACHE STRING "emcc optimisation level of the wasm link (Release)")
  set(ANECHOIC_WASM_OUTPUT_DIR ${CMAKE_SOURCE_DIR}/public/wasm CACHE PATH "where anechoic.js and anechoic.wasm go")
  file(GLOB ANECHOIC_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/bindings/*.cpp)
  add_executable(anechoic_wasm ${ANECHOIC_BINDING_SOURCES})
  target_link_libraries(anechoic_wasm PRIVATE anechoic_core)
  target_compile_options(anechoic_wasm PRIVATE -Wall -Wextra -fexceptions)
  target_compile_definitions(anechoic_wasm PRIVATE ANECHOIC_APP_VERSION="${ANECHOIC_APP_VERSION}")
  set_target_properties(anechoic_wasm PROPERTIES
    OUTPUT_NAME anechoic
    SUFFIX ".js"
    RUNTIME_OUTPUT_DIRECTORY ${ANECHOIC_WASM_OUTPUT_DIR})
  target_link_options(anechoic_wasm PRIVATE
    --bind -fexceptions $<$<CONFIG:Release>:${ANECHOIC_WASM_LINK_OPT}>
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createAnechoicModule
    -sENVIRONMENT=web,worker
    -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=1073741824
    -sFILESYSTEM=0
    # No eval or new Function: the page's Content-Security-Policy forbids them.
    -sDYNAMIC_EXECUTION=0)

  # The benchmarks of pure core work (no files) also as Node programs, build/wasm/bench_*.cjs, so
  # native and wasm are timed on the very same code. Built by scripts/bench.sh only.
  foreach(name bench_synthesis bench_emotion)
    add_executable(${name}_wasm EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/bench/${name}.cpp)
    target_link_libraries(${name}_wasm PRIVATE anechoic_core)
    target_compile_options(${name}_wasm PRIVATE -Wall -Wextra -fexceptions)
    set_target_properties(${name}_wasm PROPERTIES OUTPUT_NAME ${name} SUFFIX ".cjs")
    target_link_options(${name}_wasm PRIVATE -fexceptions $<$<CONFIG:Release>:${ANECHOIC_WASM_LINK_OPT}>
      # SINGLE_FILE: Node 20 has fetch, which 3.1.6 would try on a file path.
      -sENVIRONMENT=node -sSINGLE_FILE=1 -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=1073741824)
  endforeach()
  add_custom_target(wasm_benchmarks DEPENDS bench_synthesis_wasm bench_emotion_wasm)
else()
  # ---- native: tests, CLI -------------------------------------------------
  enable_testing()
  find_package(GTest REQUIRED)
  # One test executable per tests/cpp/<stage>/test_*.cpp, linked to its stage's library only
  # (io and math tests build without the rest of the core), plus the demo generator for the
  # stages whose tests run on generated walks; the demo's tests measure its walks with gait/.
  include(GoogleTest)
  # The test programs compile at -O1 around one precompiled header (test_pch.hpp) that they all
  # reuse: they call the core, which stays at -O3, and most of their compile time went to parsing
  # the same headers 40 times and to optimising GoogleTest's assertion macros.
  set(ANECHOIC_TEST_OPTIONS -Wall -Wextra -O1)
  set(ANECHOIC_TEST_DEFINITIONS ANECHOIC_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  add_library(anechoic_test_pch OBJECT ${CMAKE_SOURCE_DIR}/tests/cpp/support/test_pch.cpp)
  target_link_libraries(anechoic_test_pch PRIVATE GTest::gtest Threads::Threads)
  target_include_directories(anechoic_test_pch SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIR} ${ANECHOIC_DEPS_DIR})
  target_compile_options(anechoic_test_pch PRIVATE ${ANECHOIC_TEST_OPTIONS})
  target_compile_definitions(anechoic_test_pch PRIVATE ${ANECHOIC_TEST_DEFINITIONS})
  target_precompile_headers(anechoic_test_pch PRIVATE ${CMAKE_SOURCE_DIR}/tests/cpp/support/test_pch.hpp)
  # ctest starts the tests with the highest COST first. These programs hold the longest tests
  # (SeparationRecovery's 32-restart signed fits alone are about 70 s of CPU): started in file
  # order, they came last and ran alone at the end of the two-at-a-time run.
  set(ANECHOIC_LONG_TESTS test_separation_recovery test_separation_real_walks test_validation test_emotion_agreement)
  set(ANECHOIC_TEST_STAGES io math kinematics gait separation emotion pipeline synthesis stimuli demo)
  foreach(stage ${ANECHOIC_TEST_STAGES})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cpp/${stage}/test_*.cpp)
    foreach(src ${sources})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      set(libraries anechoic_${stage})
      if(stage STREQUAL "demo")
        list(APPEND libraries anechoic_gait)  # the generated walks are measured by the real pipeline
      elseif(NOT stage MATCHES "^(io|math)$")
        list(APPEND libraries anechoic_demo)
      endif()
      target_link_libraries(${name} PRIVATE ${libraries} GTest::gtest GTest::gtest_main Threads::Threads)
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/cpp/support)
      target_compile_options(${name} PRIVATE ${ANECHOIC_TEST_OPTIONS})
      target_compile_definitions(${name} PRIVATE ${ANECHOIC_TEST_DEFINITIONS})
      target_precompile_headers(${name} REUSE_FROM anechoic_test_pch)
      if(name IN_LIST ANECHOIC_LONG_TESTS)
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST 1000)
      else()
        gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
      endif()
    endforeach()
  endforeach()

  file(GLOB ANECHOIC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/cli/*.cpp)
  add_executable(anechoic ${ANECHOIC_CLI_SOURCES})
  target_link_libraries(anechoic PRIVATE anechoic_core Threads::Threads)
  target_compile_options(anechoic PRIVATE -Wall -Wextra)
  target_compile_definitions(anechoic PRIVATE ANECHOIC_APP_VERSION="${ANECHOIC_APP_VERSION}")
  install(TARGETS anechoic RUNTIME DESTINATION bin)

  # Native benchmarks: each bench/bench_*.cpp is its own executable, built and run by npm run bench
  # (target native_benchmarks), not by the default build that the tests need.
  file(GLOB ANECHOIC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/bench_*.cpp)
  add_custom_target(native_benchmarks)
  foreach(src ${ANECHOIC_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src})
    add_dependencies(native_benchmarks ${name})
    target_link_libraries(${name} PRIVATE anechoic_core Threads::Threads)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    target_compile_definitions(${name} PRIVATE ANECHOIC_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  endforeach()

  if(ANECHOIC_FUZZ)
    # The code under test needs coverage feedback and sanitizer checks, not only the harness.
    target_compile_options(anechoic_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
    file(GLOB ANECHOIC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/*.cpp)
    foreach(src ${ANECHOIC_FUZZ_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      if(name STREQUAL "fuzz_stimulus_manifest")
        # The design/manifest reader only (stimulus_spec.cpp needs no other stage), instrumented with the harness.
        add_executable(${name} ${src} ${ANECHOIC_CORE_DIR}/stimuli/stimulus_spec.cpp)
        target_include_directories(${name} PRIVATE ${ANECHOIC_CORE_DIR}/stimuli)
      else()
        add_executable(${name} ${src})
      endif()
      target_link_libraries(${name} PRIVATE anechoic_io)
      target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
      target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    endforeach()
  endif()
endif()
