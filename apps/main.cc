// SPDX-License-Identifier: BSD-3-Clause
// The `subsim` executable: the command line of apps/cli.cc and apps/cmd_*.cc (docs/cli.md).
int subsim_main(int argc, char** argv);

int main(int argc, char** argv) { return subsim_main(argc, argv); }
