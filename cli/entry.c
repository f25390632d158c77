/* The program's entry point, alone in its file: fuzz/fuzz_cli.c links the
 * rest of cli/ and calls slew_main itself. */
#include "cli.h"

int main(int argc, char **argv)
{
    return slew_main(argc, argv);
}
