# ctest docs.cli: a generated document is the output of the command that generates it.
# Usage: cmake -DPROGRAM=<program> -DSUBCOMMAND=<its argument> -DDOC=<file> -DREGENERATE=<how> -P generated_doc_test.cmake
set(COMMAND ${PROGRAM} ${SUBCOMMAND})
execute_process(COMMAND ${COMMAND} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "`${PROGRAM} ${SUBCOMMAND}` exited ${rc}")
endif()
file(READ ${DOC} written)
if(NOT generated STREQUAL written)
  message(FATAL_ERROR "${DOC} is not the output of `${PROGRAM} ${SUBCOMMAND}` (regenerate: ${REGENERATE})")
endif()
message(STATUS "${DOC} is the output of `${PROGRAM} ${SUBCOMMAND}`")
