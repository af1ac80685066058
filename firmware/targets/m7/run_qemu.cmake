# run_qemu.cmake — ctest m7_replay_qemu: runs the image under qemu-system-arm and passes only if the image's
# exit status (semihosting SYS_EXIT_EXTENDED, QEMU's own exit status) is 0 AND it printed "PASS: ".
# (ctest's PASS_REGULAR_EXPRESSION alone would ignore the exit status; the exit status alone would pass an
# image that never got as far as printing.) The output is echoed for the log.
# cmake -DQEMU=qemu-system-arm -DELF=<image.elf> [-DEXPECT="PASS: bit-identical"] -P run_qemu.cmake
execute_process(
  COMMAND ${QEMU} -M mps2-an500 -nographic -monitor none -serial none
          -semihosting-config enable=on,target=native -icount shift=0 -kernel ${ELF}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 240)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the M7 image exited with status ${rc} (1 rows, 2 instruction budget, 3 stack, 125 fault)")
endif()
if(NOT DEFINED EXPECT)
  set(EXPECT "PASS: ")
endif()
string(FIND "${out}${err}" "${EXPECT}" at)
if(at LESS 0)
  message(FATAL_ERROR "the M7 image exited 0 without reporting '${EXPECT}'")
endif()
