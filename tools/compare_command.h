#pragma once
// `otvec compare`: the subcommand's entry point (argv[0] is "compare").
int compare_main(int argc, char** argv);
