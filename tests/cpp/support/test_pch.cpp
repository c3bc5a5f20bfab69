// Compiles tests/cpp/support/test_pch.hpp once; every test program reuses that precompiled header.
