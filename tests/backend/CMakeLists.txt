# Backend tests. device_test is the shared conformance suite, run once per backend.
nlbt_add_test(test_device SOURCES device_test.cpp PER_BACKEND)
