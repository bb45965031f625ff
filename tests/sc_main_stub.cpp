// libsystemc refers to sc_main; the tests have their own main (Catch2) and call sc_start directly.
extern "C" int sc_main(int, char**) { return 0; }
