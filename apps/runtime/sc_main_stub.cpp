// libsystemc refers to sc_main; every plensim program (the CLI, the tests, the benchmarks) has its
// own main and calls sc_start directly, so this one is never called.
extern "C" int sc_main(int, char**) { return 0; }
