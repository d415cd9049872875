// Test fixture: a shared library that is not a component (no entry point).
extern "C" __attribute__((visibility("default"))) int not_a_component() { return 42; }
