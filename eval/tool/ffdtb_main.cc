#include "eval/tool/cli.h"

int main(int argc, char** argv) { return ffd::eval::RunCli(argc, argv); }
