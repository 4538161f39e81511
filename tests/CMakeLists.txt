find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)

# A few focused translation units; each doctest case becomes a CTest test.
function(wetdem_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE wetdem::wetdem wetdem_dev doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # one thread per test process unless a test asks for more (ctest runs tests side by side)
  doctest_discover_tests(${name} TEST_PREFIX "${name}: "
    PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endfunction()

wetdem_test(test_contact test_main.cpp test_contact.cpp)
wetdem_test(test_engine test_main.cpp test_engine.cpp)
wetdem_test(test_transfer test_main.cpp test_transfer.cpp)

# ---- the README's example, verbatim
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE wetdem::wetdem wetdem_dev)
add_test(NAME "readme: example runs" COMMAND readme_example)

# ---- compile-fail tests: the same source must build without SHOULD_FAIL and not build with it
file(GLOB WETDEM_FAILTESTS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src ${WETDEM_FAILTESTS})
  get_filename_component(stem ${src} NAME_WE)
  foreach(mode ok fail)
    add_library(failtest_${stem}_${mode} OBJECT EXCLUDE_FROM_ALL ${src})
    target_link_libraries(failtest_${stem}_${mode} PRIVATE wetdem::wetdem)
    if(mode STREQUAL fail)
      target_compile_definitions(failtest_${stem}_${mode} PRIVATE SHOULD_FAIL)
    endif()
    add_test(NAME "compile_fail: ${stem} (${mode})"
      COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target failtest_${stem}_${mode} --config $<CONFIG>)
    if(mode STREQUAL fail)
      set_tests_properties("compile_fail: ${stem} (${mode})" PROPERTIES WILL_FAIL TRUE)
    endif()
  endforeach()
endforeach()

# ---- consumers: an installed package (find_package) and add_subdirectory
add_test(NAME "package: install"
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CMAKE_BINARY_DIR}/test-install)
add_test(NAME "package: find_package consumer"
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DBINARY=${CMAKE_BINARY_DIR}/consumer-find -DPREFIX=${CMAKE_BINARY_DIR}/test-install
    -DMODE=find_package -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties("package: find_package consumer" PROPERTIES DEPENDS "package: install")
add_test(NAME "package: add_subdirectory consumer"
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DBINARY=${CMAKE_BINARY_DIR}/consumer-sub -DWETDEM_SOURCE=${PROJECT_SOURCE_DIR}
    -DMODE=add_subdirectory -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

# ---- examples as tools: CLI contracts and the VTU output read back by an independent reader
if(WETDEM_BUILD_EXAMPLES)
  find_program(WETDEM_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME "cli: impact JSON and analytic Hertz"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_impact.py $<TARGET_FILE:impact>)
  add_test(NAME "cli: bridge JSON against Mikami and Willett"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bridge.py $<TARGET_FILE:bridge>)
  add_test(NAME "cli: rheometer box shears homogeneously at the imposed rates (Lees-Edwards)"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_rheometer_box.py $<TARGET_FILE:rheometer>)
  # contacts calibrated on packings 1001-1012 (docs/rheometer.md); packings 1-6 are new to them
  add_test(NAME "cli: rheometer recovers the wanted Bingham parameters on packings its calibration did not see"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_rheometer_recovery.py $<TARGET_FILE:rheometer>
            ${PROJECT_SOURCE_DIR}/examples/rheometer/recovery.py 1,2,3,4,5,6
            82.22482768809442 0.0754128866544155)
  set_tests_properties("cli: rheometer recovers the wanted Bingham parameters on packings its calibration did not see"
    PROPERTIES PROCESSORS 2 TIMEOUT 900 COST 1000)
  add_test(NAME "cli: imbibition against the analytic Washburn solution"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_imbibition.py $<TARGET_FILE:imbibition>)
  add_test(NAME "cli: transfer_pair Figure 4 scenarios"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_transfer_pair.py $<TARGET_FILE:transfer_pair>)
  add_test(NAME "cli: wet_box conservation over 1e6 steps (1 thread)"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_wet_box.py $<TARGET_FILE:wet_box> 1000000 200 1)
  add_test(NAME "cli: wet_box conservation (2 threads)"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_wet_box.py $<TARGET_FILE:wet_box> 50000 2000 2)
  set_tests_properties("cli: wet_box conservation (2 threads)" PROPERTIES PROCESSORS 2 COST 900
    ENVIRONMENT "OMP_WAIT_POLICY=passive")
  add_test(NAME "cli: repose, wet heap steeper than dry"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_repose.py $<TARGET_FILE:repose>)
  add_test(NAME "cli: mortar_mixer short run"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mortar_mixer.py $<TARGET_FILE:mortar_mixer>
      ${CMAKE_BINARY_DIR}/mortar-check)
  add_test(NAME "cli: concrete_mixer short run wets the mix, conserves water, resumes bit for bit"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_concrete_mixer.py $<TARGET_FILE:concrete_mixer>
      ${CMAKE_BINARY_DIR}/concrete-check)
  add_test(NAME "cli: concrete_mixer power rises with the bridges, drops as the mix liquefies (Figure 12)"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_concrete_power.py $<TARGET_FILE:concrete_mixer>
      ${CMAKE_BINARY_DIR}/concrete-power-check)
  # the longest tests first (a fresh clone has no timing history): the two-core ones cannot
  # overlap anything, and the concrete mixer's 3-4 minutes should not be the run's tail
  set_tests_properties("cli: concrete_mixer power rises with the bridges, drops as the mix liquefies (Figure 12)"
    PROPERTIES COST 800)
  add_test(NAME "cli: mortar_mixer checkpoint and resume give the uninterrupted run"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mortar_resume.py $<TARGET_FILE:mortar_mixer>
      ${CMAKE_BINARY_DIR}/mortar-resume-check)
  add_test(NAME "io: VTU read back with meshio"
    COMMAND ${WETDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_vtu.py $<TARGET_FILE:drum>
      ${CMAKE_BINARY_DIR}/vtu-check)
endif()
wetdem_test(test_mesh test_main.cpp test_mesh.cpp)
target_compile_definitions(test_mesh PRIVATE WETDEM_MESH_DIR="${PROJECT_SOURCE_DIR}/examples/meshes")
wetdem_test(test_bridge test_main.cpp test_bridge.cpp)
wetdem_test(test_bingham test_main.cpp test_bingham.cpp)
wetdem_test(test_periodic test_main.cpp test_periodic.cpp)
wetdem_test(test_checkpoint test_main.cpp test_checkpoint.cpp)
target_compile_definitions(test_checkpoint PRIVATE WETDEM_MESH_DIR="${PROJECT_SOURCE_DIR}/examples/meshes")
wetdem_test(test_drum_regime test_main.cpp test_drum_regime.cpp)
target_compile_definitions(test_drum_regime PRIVATE WETDEM_MESH_DIR="${PROJECT_SOURCE_DIR}/examples/meshes")
