# Tests are added in tests/CMakeLists.txt below; see doc/testing.md.
