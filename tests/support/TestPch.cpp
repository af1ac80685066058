// TestPch.cpp — the one translation unit of auv_test_pch, the target whose precompiled header the
// GoogleTest programs of tests/CMakeLists.txt reuse (auv_add_gtests). Nothing else lives here.
namespace auv::test {
int testPchAnchor() {
  return 0;
}
}  // namespace auv::test
