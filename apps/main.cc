// The `subsim` executable: the command line of apps/subsim.cc (docs/cli.md).
int subsim_main(int argc, char** argv);

int main(int argc, char** argv) { return subsim_main(argc, argv); }
