# ctest abi.library_consumer: install this build to a temporary prefix, build
# tests/abi/library_consumer (a program linking pdrnav::pdrnav) against that prefix only, run
# it on a bundled walk and check its footfalls are the installed `pdrnav run`'s. Also compiles
# every installed header on its own (the installed set is closed under #include), and checks
# the package's link interface names no private dependency.
# Inputs: PDRNAV_BUILD_DIR PDRNAV_SOURCE_DIR WORK_DIR CXX_COMPILER GENERATOR WALK
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)

run(${CMAKE_COMMAND} --install ${PDRNAV_BUILD_DIR} --prefix ${prefix})
file(GLOB libraries RELATIVE ${prefix} ${prefix}/lib*/libpdrnav.so.*)
string(REPLACE "." "\\." soversion_pattern "${SOVERSION}")
if(NOT libraries MATCHES "libpdrnav\\.so\\.${soversion_pattern}(;|$)")
  message(FATAL_ERROR "no libpdrnav.so.${SOVERSION} (its SONAME) installed: ${libraries}")
endif()
file(GLOB targets ${prefix}/lib*/cmake/pdrnav/pdrnavTargets.cmake)
file(READ "${targets}" exported)
if(exported MATCHES "yaml|ZLIB|GeographicLib|tinyxml2")
  message(FATAL_ERROR "the exported link interface names a private dependency (${targets})")
endif()

# One translation unit per installed header, each including only that header.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/pdrnav/*.hpp ${prefix}/include/pdrnav/*.h)
foreach(h IN LISTS headers)
  string(MAKE_C_IDENTIFIER "${h}" id)
  file(WRITE ${WORK_DIR}/headers/${id}.cpp "#include \"${h}\"\n")
endforeach()

run(${CMAKE_COMMAND} -S ${PDRNAV_SOURCE_DIR}/tests/abi/library_consumer -B ${consumer_build}
    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DPDRNAV_HEADER_CHECK_DIR=${WORK_DIR}/headers
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${consumer_build} --parallel 2)

run(${consumer_build}/footfalls ${WALK} lord-3dm-gx5-25)
set(consumer_output "${run_output}")
string(REGEX MATCHALL "footfall [0-9]+ t " lines "${consumer_output}")
list(LENGTH lines printed)
if(NOT consumer_output MATCHES "pdrnav [0-9.]+: ([0-9]+) footfalls")
  message(FATAL_ERROR "the consumer printed no total:\n${consumer_output}")
endif()
set(total ${CMAKE_MATCH_1})

run(${prefix}/bin/pdrnav run --config ${prefix}/share/pdrnav/config/pdr-only.yaml --sensor lord-3dm-gx5-25
    --input ${WALK} --output ${WORK_DIR}/track.csv --no-progress --json)
string(JSON cli_footfalls GET "${run_output}" footfalls)

if(NOT printed EQUAL total OR NOT total EQUAL cli_footfalls OR NOT total EQUAL 63)
  message(FATAL_ERROR "footfalls: the consumer printed ${printed}, counted ${total}; pdrnav run ${cli_footfalls}; expected 63\n${consumer_output}")
endif()
list(LENGTH headers nheaders)
message(STATUS "library consumer: ${printed} footfalls, as pdrnav run; ${nheaders} installed headers compile on their own")
