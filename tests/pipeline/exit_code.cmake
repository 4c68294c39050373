# hsgsim check on a case with an unknown key must exit 2 and name the line and key.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad.toml "[pbm.time]\nend = \"10 s\"\nouptuts = 3\n")
execute_process(COMMAND ${HSGSIM} check ${CMAKE_CURRENT_BINARY_DIR}/bad.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}: ${err}")
endif()
if(NOT err MATCHES "bad.toml:3:[0-9]+: pbm.time.ouptuts" OR NOT err MATCHES "did you mean 'pbm.time.outputs'")
  message(FATAL_ERROR "message lacks location or suggestion: ${err}")
endif()
