# Regression suite (README.md): three small scenes (dry, wet, fluid) run with simulate and compared
# with the stored results in reference/ by regression_compare, bit for bit unless SCENE.tolerances
# says otherwise. Each test: regression.sh BIN_DIR SOURCE_DIR WORK_DIR SCENE.
add_executable(regression_compare regression_compare.cpp)
target_link_libraries(regression_compare PRIVATE idem::io)
set_target_properties(regression_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

foreach(scene dry wet fluid)
  add_test(NAME regression.${scene}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/test-work/regression_${scene} ${scene})
  set_tests_properties(regression.${scene} PROPERTIES LABELS regression TIMEOUT 300)
endforeach()
