# check_size.cmake — ctest m7_image_size: arm-none-eabi-size (Berkeley format) of the image within budget:
#   flash = text + data (the .data load image lives in flash) ≤ FLASH_BUDGET,
#   RAM   = data + bss + STACK_BYTES (m7.ld's __stack_size)  ≤ RAM_BUDGET.
# cmake -DSIZE=arm-none-eabi-size -DELF=<image.elf> -DFLASH_BUDGET=<B> -DRAM_BUDGET=<B> -DSTACK_BYTES=<B> -P …
cmake_policy(SET CMP0007 NEW)  # lists keep empty elements (nm output lines)
execute_process(COMMAND ${SIZE} ${ELF} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SIZE} ${ELF} failed (${rc})")
endif()
string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" row "${out}")
if(NOT row)
  message(FATAL_ERROR "cannot read the size of ${ELF}:\n${out}")
endif()
set(text ${CMAKE_MATCH_1})
set(data ${CMAKE_MATCH_2})
set(bss ${CMAKE_MATCH_3})
math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss} + ${STACK_BYTES}")
message(STATUS "${out}")
message(STATUS "text ${text} data ${data} bss ${bss}: flash ${flash} of ${FLASH_BUDGET} B, "
               "RAM ${ram} (incl. ${STACK_BYTES} B stack) of ${RAM_BUDGET} B")
if(flash GREATER FLASH_BUDGET OR ram GREATER RAM_BUDGET)
  message(FATAL_ERROR "the M7 image exceeds its budget")
endif()
