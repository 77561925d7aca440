// Command-line front end: `bfsim check|run|test ...`. Exit codes: 0 ok, 1 a check failed,
// 2 bad input, 130/143 interrupted by SIGINT/SIGTERM.
#pragma once

namespace bfsim::cli {

int main(int argc, char** argv);

}  // namespace bfsim::cli
