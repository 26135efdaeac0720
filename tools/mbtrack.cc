// Entry point of the `mbtrack` command-line tool.
#include "mbtrack/apps/cli.h"

int main(int argc, char** argv) { return mbtrack::RunCli(argc, argv); }
