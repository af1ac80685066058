# The repository is self-contained: every document a comment, script or page cites is in the tree
# (docs/README.md). check_citations.py (Python 3 standard library) scans the git-tracked text files; its
# self-test runs it on built-in fixtures and fails unless each bad one is reported. Host-side checks of the
# source tree: registered for host builds only (a cross build's suite is about target binaries).
if(NOT CMAKE_CROSSCOMPILING)
  find_program(AUV_DOCS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT AUV_DOCS_PYTHON3)
    find_program(AUV_DOCS_PYTHON3 NAMES python3 REQUIRED)
  endif()
  add_test(NAME Docs.CommentsCiteOnlyFilesInTheRepository
    COMMAND ${AUV_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.py --root ${PROJECT_SOURCE_DIR})
  add_test(NAME Docs.CitationCheckerReportsEveryBadFixture
    COMMAND ${AUV_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.py --self-test)
  set_tests_properties(Docs.CommentsCiteOnlyFilesInTheRepository Docs.CitationCheckerReportsEveryBadFixture
    PROPERTIES LABELS unit TIMEOUT 60)
endif()
