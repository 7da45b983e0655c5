// forcelab: the program. The command line is fixed by the contract (README, "Command line").
#include "app/cli.hpp"

int main(int argc, char** argv) { return forcelab::app::runCli(argc, argv); }
