# The header-only helpers of interfaces/insd every library and plugin shares: the one clock
# (time.hpp) and the rules for names in records (fixed_name.hpp).
insd_add_test(test_interfaces SOURCES time_test.cpp fixed_name_test.cpp LIBS insd_interfaces TIMEOUT 60)
