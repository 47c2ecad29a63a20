#include "cosim/cli.hpp"

int main(int argc, char** argv) {
    return cosim::runCli(argc, argv);
}
