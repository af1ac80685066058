# auv_core: the control core. Links only Eigen. No OS, thread or I/O headers (tests/tools check it),
# no exceptions, no RTTI, no heap after init (tests/core/NoHeapTest.cpp proves it).
auv_glob_library(auv_core
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/nn
              ${CMAKE_CURRENT_SOURCE_DIR}/reference ${CMAKE_CURRENT_SOURCE_DIR}/allocation
              ${CMAKE_CURRENT_SOURCE_DIR}/ct
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS auv_embedded_flags)
# Eigen's run-time heap guard is compiled in everywhere the core is used: it costs nothing unless a test
# switches allocation off (Eigen::internal::set_is_malloc_allowed(false)), and then any Eigen heap use asserts.
target_compile_definitions(auv_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)
