// libsystemc refers to sc_main; the CLI has its own main and call sc_start directly.
extern "C" int sc_main(int, char**) { return 0; }
