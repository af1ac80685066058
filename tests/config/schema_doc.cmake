# schema_doc.cmake — docs/config-schema.md is what `auv_fw --print-schema` prints now (the schema is printed
# from the loaders' parameter tables, so the committed page cannot drift from what the loaders check).
#   cmake -DFW=<auv_fw> -DDOC=<repo>/docs/config-schema.md -DWORK=<dir> [-DEMULATOR="qemu-aarch64;-L;…"]
#         -P schema_doc.cmake
cmake_minimum_required(VERSION 3.25)
foreach(v FW DOC WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "schema_doc.cmake: -D${v}=... is required")
  endif()
endforeach()
execute_process(COMMAND ${EMULATOR} ${FW} --print-schema RESULT_VARIABLE rc OUTPUT_VARIABLE printed
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_fw --print-schema failed (${rc}): ${err}")
endif()
file(READ ${DOC} committed)
if(NOT printed STREQUAL committed)
  file(MAKE_DIRECTORY ${WORK})
  file(WRITE ${WORK}/config-schema.md "${printed}")
  execute_process(COMMAND diff -u ${DOC} ${WORK}/config-schema.md OUTPUT_VARIABLE d)
  message(FATAL_ERROR "docs/config-schema.md differs from `auv_fw --print-schema` (a parameter table in "
                      "firmware/config changed). Regenerate it from the source folder:\n"
                      "  build/<dir>/firmware/runtime/auv_fw --print-schema > docs/config-schema.md\n"
                      "and commit it with the change (docs/configuration.md §5).\n${d}")
endif()
