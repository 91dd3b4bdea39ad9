// A shared library that is not a catchsim plug-in: it has no catchsim_plugin_v1 entry point.
extern "C" int catchsim_test_not_a_plugin() { return 0; }
