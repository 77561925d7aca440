#include "cli/cli.hpp"

int main(int argc, char** argv) { return bfsim::cli::main(argc, argv); }
