# cross_identity.cmake — the closed-loop results are the same bits on every target (docs/vehicle-computer.md).
# Runs auv_offline (natively, or under qemu-user in a cross build: EMULATOR) on the shipped scenarios and
# compares the SHA-256 of every file it writes with a committed list. The host build and each cross build
# compare with the same list, so a pass on both means the x86-64 and the target runs wrote byte-identical
# CSVs (50 Hz rows of every signal in shortest round-trip decimals, i.e. the doubles themselves).
#
# Two lists, one per kind of libm (docs/vehicle-computer.md, "Same results on every target"): the project's
# own arithmetic contracts nothing (-ffp-contract=off, scalar Eigen), but glibc's sin, cos, exp, log, pow,
# atan… use fused multiply-add where the machine has it, and their last bit depends on it.
#   tests/data/cross/offline_digests.txt        LIBM=fma:   x86-64 with FMA and AVX2 (glibc picks its FMA
#                                                           variants at run time), aarch64 (always fused)
#   tests/data/cross/offline_digests_nofma.txt  LIBM=nofma: armhf (VFPv3-D16 has no FMA), an x86-64 without
#                                                           FMA or AVX2, or one run with
#                                                           GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA
# LIBM=auto (the default) reads the machine: on x86-64 the fma and avx2 flags of /proc/cpuinfo, and whether
# GLIBC_TUNABLES turns either off.
#   cmake -DOFFLINE=<auv_offline> -DSOURCE=<repo> -DWORK=<dir> [-DEMULATOR="qemu-aarch64;-L;/usr/..."]
#         [-DLIBM=auto|fma|nofma] [-DWRITE=ON] -P cross_identity.cmake
# WRITE=ON rewrites the selected list from this run (after a change that moves results on purpose; run it
# with the host build twice, the second time with GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA, then let the cross
# suites confirm the targets agree).
cmake_minimum_required(VERSION 3.25)
foreach(v OFFLINE SOURCE WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "cross_identity.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT DEFINED LIBM OR LIBM STREQUAL "auto")
  set(LIBM nofma)
  if(EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo flags REGEX "^flags" LIMIT_COUNT 1)
    if(flags MATCHES " fma( |$)" AND flags MATCHES " avx2( |$)" AND NOT "$ENV{GLIBC_TUNABLES}" MATCHES "-(FMA|AVX2)")
      set(LIBM fma)
    endif()
  endif()
endif()
if(LIBM STREQUAL "fma")
  set(digests ${SOURCE}/tests/data/cross/offline_digests.txt)
elseif(LIBM STREQUAL "nofma")
  set(digests ${SOURCE}/tests/data/cross/offline_digests_nofma.txt)
else()
  message(FATAL_ERROR "cross_identity.cmake: LIBM must be auto, fma or nofma, got '${LIBM}'")
endif()
message(STATUS "libm kind: ${LIBM}, digests: ${digests}")

# scenario | duration override [s] | controllers. Kept short: under qemu-user a simulated second of one
# controller costs about 0.4 s of one core (aarch64, this machine), and identity shows from the first step
# that differs; each run still passes the events that matter.
set(runs
  "npsauv_paper|100|nn,pd,ct"         # the paper's NN/PD/CT comparison: square-wave steps in all 6 DOF
  "npsauv_paper_current_noise|20|nn,pd"  # current + navigation noise (Gauss–Markov, Box–Muller: libm log/cos)
  "npsauv_paper_esc_fault|70|nn"      # thruster T1 fails at 65 s: the allocator's re-solve on the fault
  "bluerov2_heavy_square|30|nn,pd")   # the BlueROV2 Heavy, 8 T200 with third-order thruster dynamics

file(REMOVE_RECURSE ${WORK})
set(lines "")
foreach(run IN LISTS runs)
  string(REPLACE "|" ";" parts "${run}")
  list(GET parts 0 name)
  list(GET parts 1 duration)
  list(GET parts 2 controllers)
  string(REPLACE "," ";" controllers "${controllers}")
  execute_process(
    COMMAND ${EMULATOR} ${OFFLINE} -s ${SOURCE}/config/scenarios/${name}.toml -o ${WORK}/${name}
            --duration-s ${duration} -c ${controllers}
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "auv_offline on ${name} (${duration} s) failed (${rc}): ${err}")
  endif()
  # The CSVs only: metrics.md also reports the wall-clock real-time factor.
  file(GLOB outputs RELATIVE ${WORK} ${WORK}/${name}/*.csv)
  list(SORT outputs)
  foreach(f IN LISTS outputs)
    file(SHA256 ${WORK}/${f} h)
    string(APPEND lines "${h}  ${f}\n")
  endforeach()
endforeach()

if(WRITE)
  file(WRITE ${digests} "${lines}")
  message(STATUS "wrote ${digests}")
  return()
endif()
file(READ ${digests} expected)
if(NOT lines STREQUAL expected)
  file(WRITE ${WORK}/digests.txt "${lines}")
  execute_process(COMMAND diff -u ${digests} ${WORK}/digests.txt OUTPUT_VARIABLE d)
  message(FATAL_ERROR "the offline runs differ from the committed digests (${digests}):\n${d}\n"
                      "Files of this run: ${WORK}. If the change is meant, rewrite the list with the host "
                      "build (-DWRITE=ON) and check the cross suites still agree.")
endif()
string(REGEX MATCHALL "\n" n "${lines}")
list(LENGTH n count)
message(STATUS "${count} output files identical to the committed digests")
