# idem_module(NAME SOURCES ... DEPENDS ...): one library per layer, lib/NAME/{include,src}.
function(idem_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(idem_${name} STATIC ${M_SOURCES})
  add_library(idem::${name} ALIAS idem_${name})
  target_include_directories(idem_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(idem_${name} PUBLIC ${M_DEPENDS} PRIVATE ${M_PRIVATE_DEPENDS})
endfunction()

# idem_tool(NAME SOURCES ... DEPENDS ...): an executable in build/bin.
function(idem_tool name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPENDS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
