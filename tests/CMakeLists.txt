# The ctest suite. Labels: `quick` (CI, a few minutes on 2 cores) and `long` (studies).
# Helpers: vofdem_unit_test, vofdem_scene_test, vofdem_compare_test, vofdem_restart_test,
# vofdem_error_test; see doc/extending.md. Tests print reduced scalars, never timings.

find_program(NUMDIFF_EXECUTABLE numdiff REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(MPIEXEC_EXECUTABLE mpirun REQUIRED)

set(VOFDEM_TEST_DRIVER ${CMAKE_CURRENT_SOURCE_DIR}/scripts/vofdem_test.py)

# Default numdiff tolerances. `-2` is numdiff's strict mode: a number must be within both
# the relative and the absolute tolerance (without it, within either, so that an absolute
# floor of 1e-12 leaves every quantity below it unchecked, its sign included). With a
# relative tolerance and strict mode an exact zero must stay zero. Unit tests and scenes on
# one rank repeat their numbers to the last printed digit (doc/testing.md).
set(VOFDEM_UNIT_TOLERANCES "-2 -r 1e-12 -a 1e-6")
set(VOFDEM_SCENE_TOLERANCES "-2 -r 1e-12 -a 1e-6")
set(VOFDEM_SOURCE_DIR ${CMAKE_SOURCE_DIR})

# Configure every .prm.in so that tests can `include` the shipped scenes by absolute path.
file(GLOB_RECURSE _prm_in CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.prm.in)
foreach(_in ${_prm_in})
  file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_in})
  string(REGEX REPLACE "\\.in$" "" _out ${_rel})
  configure_file(${_in} ${CMAKE_CURRENT_BINARY_DIR}/${_out} @ONLY)
endforeach()

# The prm of a test: configured from .prm.in, or the file as it is.
function(_vofdem_prm _var _prm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_prm}.in)
    set(${_var} ${CMAKE_CURRENT_BINARY_DIR}/${_prm} PARENT_SCOPE)
  else()
    set(${_var} ${CMAKE_CURRENT_SOURCE_DIR}/${_prm} PARENT_SCOPE)
  endif()
endfunction()

# Set the argument VAR to VALUE unless the caller gave it.
macro(_vofdem_default _var)
  if(NOT ${_var})
    set(${_var} ${ARGN})
  endif()
endmacro()

# `--output-file` arguments of the driver for FILES (NAME=EXPECTED, or NAME), in _var.
function(_vofdem_output_files _var)
  set(_args)
  foreach(_f ${ARGN})
    if(_f MATCHES "^([^=]+)=(.+)$")
      list(APPEND _args --output-file "${CMAKE_MATCH_1}=${CMAKE_CURRENT_SOURCE_DIR}/${CMAKE_MATCH_2}")
    else()
      list(APPEND _args --output-file "${_f}")
    endif()
  endforeach()
  set(${_var} ${_args} PARENT_SCOPE)
endfunction()

function(_vofdem_labels _name _ranks _label)
  set_tests_properties(${_name} PROPERTIES LABELS "${_label}" PROCESSORS ${_ranks})
endfunction()

# A unit test: tests/unit/NAME.cc, its output compared with NAME.output by numdiff.
function(vofdem_unit_test NAME)
  cmake_parse_arguments(T "" "RANKS;TOLERANCES;LABEL" "" ${ARGN})
  _vofdem_default(T_RANKS 1)
  _vofdem_default(T_TOLERANCES ${VOFDEM_UNIT_TOLERANCES})
  _vofdem_default(T_LABEL quick)
  if(NOT TARGET unit_${NAME})
    add_executable(unit_${NAME} ${CMAKE_CURRENT_SOURCE_DIR}/unit/${NAME}.cc)
    target_link_libraries(unit_${NAME} vofdem_lib)
    deal_ii_setup_target(unit_${NAME})
  endif()
  set(_test unit/${NAME})
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/unit/${NAME}.out)
  set(_expected ${CMAKE_CURRENT_SOURCE_DIR}/unit/${NAME}.output)
  if(T_RANKS GREATER 1)
    set(_run "${MPIEXEC_EXECUTABLE} --oversubscribe -np ${T_RANKS} $<TARGET_FILE:unit_${NAME}>")
    set(_test unit/${NAME}.mpirun=${T_RANKS})
    set(_out ${CMAKE_CURRENT_BINARY_DIR}/unit/${NAME}.mpirun=${T_RANKS}.out)
    set(_expected ${CMAKE_CURRENT_SOURCE_DIR}/unit/${NAME}.mpirun=${T_RANKS}.output)
  else()
    set(_run "$<TARGET_FILE:unit_${NAME}>")
  endif()
  add_test(NAME ${_test}
    COMMAND sh -c "mkdir -p unit && cd unit && ${_run} > ${_out} && \
if [ -n \"$VOFDEM_UPDATE_EXPECTED\" ]; then cp ${_out} ${_expected}; else \
${NUMDIFF_EXECUTABLE} ${T_TOLERANCES} ${_expected} ${_out}; fi"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${_test} PROPERTIES ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;DEAL_II_NUM_THREADS=1")
  _vofdem_labels(${_test} ${T_RANKS} ${T_LABEL})
endfunction()

# A scene test: run PRM on RANKS ranks, compare statistics.csv (less IGNORE columns) with OUTPUT
# (and each output file of FILES "name=expected file" with its expected file).
function(vofdem_scene_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS;OUTPUT;IGNORE;TOLERANCES;COLUMN_TOLERANCES;LABEL;EVERY" "FILES" ${ARGN})
  _vofdem_output_files(_files ${T_FILES})
  _vofdem_default(T_EVERY 1)
  _vofdem_default(T_RANKS 1)
  _vofdem_default(T_TOLERANCES ${VOFDEM_SCENE_TOLERANCES})
  _vofdem_default(T_LABEL quick)
  _vofdem_default(T_IGNORE wall_time)
  _vofdem_prm(_prm ${T_PRM})
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} run --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME} --ranks ${T_RANKS}
      --expected ${CMAKE_CURRENT_SOURCE_DIR}/${T_OUTPUT} --ignore ${T_IGNORE}
      --tolerances "${T_TOLERANCES}" "--column-tolerances=${T_COLUMN_TOLERANCES}"
      --every ${T_EVERY} ${_files})
  _vofdem_labels(${NAME} ${T_RANKS} ${T_LABEL})
endfunction()

# The same scene on RANKS_A and RANKS_B ranks must agree within TOLERANCES (statistics.csv,
# and each output file named in FILES).
function(vofdem_compare_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS_A;RANKS_B;IGNORE;TOLERANCES;COLUMN_TOLERANCES;LABEL" "FILES" ${ARGN})
  _vofdem_output_files(_files ${T_FILES})
  _vofdem_default(T_TOLERANCES ${VOFDEM_SCENE_TOLERANCES})
  _vofdem_default(T_LABEL quick)
  _vofdem_default(T_IGNORE wall_time)
  _vofdem_prm(_prm ${T_PRM})
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} compare --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME}
      --ranks ${T_RANKS_A} --ranks-b ${T_RANKS_B} --ignore ${T_IGNORE} --tolerances "${T_TOLERANCES}"
      "--column-tolerances=${T_COLUMN_TOLERANCES}" ${_files})
  _vofdem_labels(${NAME} ${T_RANKS_B} ${T_LABEL})
endfunction()

# Unbroken run = run stopped after SPLIT_STEP steps and resumed, bit for bit (wall time aside;
# and each output file named in FILES, bit for bit).
function(vofdem_restart_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS;SPLIT_STEP;LABEL;TOLERANCES;COLUMN_TOLERANCES" "FILES" ${ARGN})
  _vofdem_output_files(_files ${T_FILES})
  _vofdem_default(T_LABEL quick)
  _vofdem_prm(_prm ${T_PRM})
  set(_tol)
  if(T_TOLERANCES)
    set(_tol "--restart-tolerances=${T_TOLERANCES}" "--column-tolerances=${T_COLUMN_TOLERANCES}")
  endif()
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} restart --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME} --ranks ${T_RANKS}
      --split-step ${T_SPLIT_STEP} ${_tol} ${_files})
  _vofdem_labels(${NAME} ${T_RANKS} ${T_LABEL})
endfunction()

# A scene that must fail with EXIT_CODE and print each MESSAGE on stderr.
function(vofdem_error_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS;EXIT_CODE;ENV" "MESSAGE;TOUCH;FILE" ${ARGN})
  _vofdem_default(T_RANKS 1)
  _vofdem_default(T_EXIT_CODE 1)
  _vofdem_prm(_prm ${T_PRM})
  set(_args)
  foreach(_m ${T_MESSAGE})
    list(APPEND _args --message "${_m}")
  endforeach()
  foreach(_t ${T_TOUCH})
    list(APPEND _args --touch "${_t}")
  endforeach()
  foreach(_f ${T_FILE})
    list(APPEND _args --file "${_f}")
  endforeach()
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} error --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME} --ranks ${T_RANKS}
      --exit-code ${T_EXIT_CODE} ${_args})
  _vofdem_labels(${NAME} ${T_RANKS} quick)
  if(T_ENV)
    # e.g. VOFDEM_INJECT_NAN=fluid:3:1.6,0.1 (include/vofdem/core/fault_injection.h)
    set_tests_properties(${NAME} PROPERTIES ENVIRONMENT "${T_ENV}")
  endif()
endfunction()


# Runs a scene at several refinement levels and checks the observed orders of convergence
# (ORDERS: "column=order" within 0.2, or "column>=order"); or, with VARY "Subsection/Entry"
# and VALUES, runs it at those values of one entry (a time step, a CFL number).
function(vofdem_convergence_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS;LEVELS;ORDERS;LABEL;VARY;VALUES" "" ${ARGN})
  _vofdem_default(T_RANKS 1)
  _vofdem_default(T_LABEL quick)
  _vofdem_prm(_prm ${T_PRM})
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} convergence --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME} --ranks ${T_RANKS}
      --levels "${T_LEVELS}" --orders "${T_ORDERS}" --vary "${T_VARY}" --values "${T_VALUES}")
  _vofdem_labels(${NAME} ${T_RANKS} ${T_LABEL})
endfunction()

# Runs a scene and checks columns of its last row against reference values
# (CHECKS "column=value:relative_tolerance,...", see scripts/vofdem_test.py), and each output
# file of FILES "name=expected file" against its expected file (FILE_TOLERANCES). With
# EXPECTED the same run is also a regression: its table (less IGNORE, every EVERY-th step)
# against that file, within TOLERANCES (strict by default, as vofdem_scene_test) and
# COLUMN_TOLERANCES.
function(vofdem_reference_test NAME)
  cmake_parse_arguments(T "" "PRM;RANKS;CHECKS;LABEL;EXPECTED;TOLERANCES;COLUMN_TOLERANCES;IGNORE;EVERY;FILE_TOLERANCES" "FILES;TOUCH" ${ARGN})
  _vofdem_output_files(_files ${T_FILES})
  foreach(_t ${T_TOUCH})
    list(APPEND _files "--touch=${_t}")
  endforeach()
  if(T_FILE_TOLERANCES)
    list(APPEND _files "--file-tolerances=${T_FILE_TOLERANCES}")
  endif()
  _vofdem_default(T_RANKS 1)
  _vofdem_default(T_LABEL quick)
  _vofdem_default(T_EVERY 1)
  _vofdem_default(T_IGNORE wall_time)
  _vofdem_default(T_TOLERANCES ${VOFDEM_SCENE_TOLERANCES})
  _vofdem_prm(_prm ${T_PRM})
  set(_expected)
  if(T_EXPECTED)
    set(_expected --expected ${CMAKE_CURRENT_SOURCE_DIR}/${T_EXPECTED} --every ${T_EVERY}
      --ignore ${T_IGNORE} --tolerances "${T_TOLERANCES}" "--column-tolerances=${T_COLUMN_TOLERANCES}")
  endif()
  add_test(NAME ${NAME}
    COMMAND ${Python3_EXECUTABLE} ${VOFDEM_TEST_DRIVER} reference --vofdem $<TARGET_FILE:vofdem>
      --prm ${_prm} --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${NAME} --ranks ${T_RANKS}
      --checks "${T_CHECKS}" ${_expected} ${_files})
  _vofdem_labels(${NAME} ${T_RANKS} ${T_LABEL})
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/tests.cmake)
